#include "host/mapping/laser_scan.h"

#include <cmath>
#include <limits>

#include "common/error.h"

namespace apprentice::mapping {

std::vector<Eigen::Vector2d> scanEndpoints(const LaserScan& scan, int stride, double min_range_m) {
  std::vector<Eigen::Vector2d> out;
  if (stride < 1) stride = 1;
  out.reserve(scan.ranges_m.size() / stride + 1);
  for (size_t i = 0; i < scan.ranges_m.size(); i += stride) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < min_range_m || r > scan.max_range_m) continue;
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    out.emplace_back(scan.mount_forward_m + r * std::cos(a), r * std::sin(a));
  }
  return out;
}

int maskAround(LaserScan& scan, const Eigen::Vector2d& point, double radius_m) {
  int marked = 0;
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r)) continue;
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector2d end(scan.mount_forward_m + r * std::cos(a), r * std::sin(a));
    if ((end - point).norm() <= radius_m) {
      scan.ranges_m[i] = std::numeric_limits<double>::quiet_NaN();
      ++marked;
    }
  }
  return marked;
}

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta_rad), s = std::sin(a.theta_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m,
          wrapToPi_rad(a.theta_rad + b.theta_rad)};
}

Pose2 between(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta_rad), s = std::sin(a.theta_rad);
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  return {c * dx + s * dy, -s * dx + c * dy, wrapToPi_rad(b.theta_rad - a.theta_rad)};
}

Eigen::Vector2d transformPoint(const Pose2& a, const Eigen::Vector2d& p) {
  const double c = std::cos(a.theta_rad), s = std::sin(a.theta_rad);
  return {a.x_m + c * p.x() - s * p.y(), a.y_m + s * p.x() + c * p.y()};
}

WheelOdometry::WheelOdometry(const OdometryParams& params) : params_(params) {
  if (!(params.wheel_radius_m > 0) || !(params.track_m > 0) || params.ticks_per_rev <= 0)
    throw Error("odometry: wheel_radius_m, track_m and ticks_per_rev must be > 0");
}

void WheelOdometry::update(int32_t left, int32_t right) {
  if (!started_) {
    started_ = true;
    left_ = left;
    right_ = right;
    return;
  }
  // Differences of wrapping 32-bit counters, computed without signed overflow.
  const auto diff = [](int32_t now, int32_t before) {
    return static_cast<int32_t>(static_cast<uint32_t>(now) - static_cast<uint32_t>(before));
  };
  const double m_per_tick = 2 * M_PI * params_.wheel_radius_m / params_.ticks_per_rev;
  const double dl = diff(left, left_) * m_per_tick, dr = diff(right, right_) * m_per_tick;
  left_ = left;
  right_ = right;
  const double ds = (dl + dr) / 2, dth = (dr - dl) / params_.track_m;
  const double mid = pose_.theta_rad + dth / 2;
  pose_.x_m += ds * std::cos(mid);
  pose_.y_m += ds * std::sin(mid);
  pose_.theta_rad = wrapToPi_rad(pose_.theta_rad + dth);
  travelled_m_ += std::abs(ds);
}

}  // namespace apprentice::mapping
