#include "host/mapping/triangulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "common/error.h"

namespace apprentice::mapping {

BearingRay rayOfDetection(const Pose2& robot_pose, double bearing_in_robot_rad) {
  return {robot_pose.position_m(), wrapToPi_rad(robot_pose.theta_rad + bearing_in_robot_rad)};
}

Triangulation triangulate(const std::vector<BearingRay>& rays, const TriangulationParams& params) {
  if (!(params.min_crossing_angle_rad > 0 && params.min_crossing_angle_rad <= M_PI / 2)) {
    std::ostringstream msg;
    msg << "triangulation: min_crossing_angle_rad must be in (0, pi/2], got "
        << params.min_crossing_angle_rad;
    throw Error(msg.str());
  }
  for (size_t i = 0; i < rays.size(); ++i) {
    if (!rays[i].origin_m.allFinite() || !std::isfinite(rays[i].bearing_rad)) {
      std::ostringstream msg;
      msg << "triangulation: ray " << i << " is not finite (origin " << rays[i].origin_m.x() << ", "
          << rays[i].origin_m.y() << ", bearing " << rays[i].bearing_rad << ")";
      throw Error(msg.str());
    }
  }
  Triangulation t;
  t.rays = static_cast<int>(rays.size());
  if (rays.size() < 2) {
    t.reason = "an object seen " + std::to_string(rays.size()) +
               " time(s): triangulation needs at least two rays";
    return t;
  }
  std::vector<Eigen::Vector2d> dirs;
  for (const auto& r : rays) dirs.emplace_back(std::cos(r.bearing_rad), std::sin(r.bearing_rad));
  // The angle between two lines is asin |d_i x d_j|, in [0, pi/2].
  double widest_sin = 0;
  for (size_t i = 0; i < dirs.size(); ++i)
    for (size_t j = i + 1; j < dirs.size(); ++j)
      widest_sin = std::max(widest_sin, std::abs(dirs[i].x() * dirs[j].y() - dirs[i].y() * dirs[j].x()));
  t.widest_crossing_rad = std::asin(std::min(1.0, widest_sin));
  if (t.widest_crossing_rad < params.min_crossing_angle_rad) {
    std::ostringstream msg;
    msg << "the rays are near parallel: the widest pair crosses at " << t.widest_crossing_rad * 180 / M_PI
        << " deg, below min_crossing_angle_rad (" << params.min_crossing_angle_rad * 180 / M_PI
        << " deg); view the object from further apart";
    t.reason = msg.str();
    return t;
  }
  // Normal equations of sum_i |(I - d_i d_i^T)(p - o_i)|^2.
  Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < rays.size(); ++i) {
    const Eigen::Matrix2d proj = Eigen::Matrix2d::Identity() - dirs[i] * dirs[i].transpose();
    a += proj;
    b += proj * rays[i].origin_m;
  }
  const Eigen::Vector2d p = a.ldlt().solve(b);
  double sum_sq = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const Eigen::Vector2d rel = p - rays[i].origin_m;
    if (rel.dot(dirs[i]) <= 0) {
      std::ostringstream msg;
      msg << "the rays meet behind the camera of ray " << i << " (at " << p.x() << ", " << p.y()
          << "): they diverge";
      t.reason = msg.str();
      return t;
    }
    const double miss = dirs[i].x() * rel.y() - dirs[i].y() * rel.x();
    sum_sq += miss * miss;
  }
  t.valid = true;
  t.position_m = p;
  t.rms_miss_m = std::sqrt(sum_sq / rays.size());
  return t;
}

}  // namespace apprentice::mapping
