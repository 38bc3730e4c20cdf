#include "host/task/geometry.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace apprentice::task {

double wrapAngle_rad(double a_rad) {
  double w = std::remainder(a_rad, 2 * M_PI);  // [-pi, pi]
  if (w <= -M_PI) w += 2 * M_PI;
  return w;
}
double wrapAngle_deg(double a_deg) {
  double w = std::remainder(a_deg, 360.0);
  if (w <= -180.0) w += 360.0;
  return w;
}
double degToRad(double deg) { return deg * M_PI / 180.0; }
double radToDeg(double rad) { return rad * 180.0 / M_PI; }

Eigen::Vector2d toWorld(const Pose2& pose, const Eigen::Vector2d& local_m) {
  return Eigen::Rotation2Dd(pose.theta_rad) * local_m + Eigen::Vector2d(pose.x_m, pose.y_m);
}

namespace {
// Half-extent of a rectangle projected on a unit axis.
double projectedRadius(const Eigen::Matrix2d& axes, const Eigen::Vector2d& half,
                       const Eigen::Vector2d& axis) {
  return half.x() * std::abs(axes.col(0).dot(axis)) + half.y() * std::abs(axes.col(1).dot(axis));
}
}  // namespace

bool footprintsOverlap(const Pose2& a, const Eigen::Vector2d& size_a_m, const Pose2& b,
                       const Eigen::Vector2d& size_b_m) {
  const Eigen::Matrix2d ra = Eigen::Rotation2Dd(a.theta_rad).toRotationMatrix();
  const Eigen::Matrix2d rb = Eigen::Rotation2Dd(b.theta_rad).toRotationMatrix();
  const Eigen::Vector2d ha = size_a_m / 2, hb = size_b_m / 2;
  const Eigen::Vector2d d(b.x_m - a.x_m, b.y_m - a.y_m);
  constexpr double kTouch_m = 1e-9;  // edges in contact are not an overlap
  for (const Eigen::Matrix2d* r : {&ra, &rb}) {
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d axis = r->col(k);
      const double gap = std::abs(d.dot(axis)) - projectedRadius(ra, ha, axis) -
                         projectedRadius(rb, hb, axis);
      if (gap >= -kTouch_m) return false;  // separating axis found
    }
  }
  return true;
}

bool sphereIntersectsBox(const Eigen::Vector3d& centre_m, double radius_m, const Pose2& box,
                         const Eigen::Vector2d& size_m, double height_m) {
  // Centre in the box frame, then the closest point of the box to it.
  const Eigen::Vector2d local =
      Eigen::Rotation2Dd(-box.theta_rad) *
      (centre_m.head<2>() - Eigen::Vector2d(box.x_m, box.y_m));
  const Eigen::Vector3d p(local.x(), local.y(), centre_m.z());
  const Eigen::Vector3d lo(-size_m.x() / 2, -size_m.y() / 2, 0.0);
  const Eigen::Vector3d hi(size_m.x() / 2, size_m.y() / 2, height_m);
  const Eigen::Vector3d closest = p.cwiseMax(lo).cwiseMin(hi);
  return (p - closest).squaredNorm() < radius_m * radius_m;
}

}  // namespace apprentice::task
