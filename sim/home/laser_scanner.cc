#include "sim/home/laser_scanner.h"

#include <cmath>
#include <limits>

#include "common/error.h"

namespace apprentice::sim::home {

LaserScanner::LaserScanner(const FloorPlan& plan, const LaserParams& params, uint64_t seed)
    : plan_(plan), params_(params), rng_(seed) {
  if (!(params.field_of_view_rad > 0) || params.field_of_view_rad > 2 * M_PI + 1e-9)
    throw Error("laser: field_of_view_rad must be in (0, 2 pi]");
  if (!(params.angular_resolution_rad > 0)) throw Error("laser: angular_resolution_rad must be > 0");
  if (!(params.max_range_m > 0)) throw Error("laser: max_range_m must be > 0");
  if (!(params.range_sigma_m >= 0)) throw Error("laser: range_sigma_m must be >= 0");
  const double n = params.field_of_view_rad / params.angular_resolution_rad;
  // A full circle does not repeat its first beam; a sector includes both ends.
  const bool full = params.field_of_view_rad > 2 * M_PI - 1e-9;
  beams_ = static_cast<int>(std::lround(n)) + (full ? 0 : 1);
}

LaserScanData LaserScanner::scan(const Pose2& base, const std::vector<LaserTarget>& targets) {
  LaserScanData out;
  const bool full = params_.field_of_view_rad > 2 * M_PI - 1e-9;
  out.angle_min_rad = full ? -M_PI : -params_.field_of_view_rad / 2;
  out.angle_increment_rad = params_.angular_resolution_rad;
  out.max_range_m = params_.max_range_m;
  out.mount_forward_m = params_.mount_forward_m;
  out.ranges_m.resize(beams_);
  const Eigen::Vector2d origin =
      base.position_m() + params_.mount_forward_m * Eigen::Vector2d(std::cos(base.theta_rad),
                                                                    std::sin(base.theta_rad));
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < beams_; ++i) {
    const double a = base.theta_rad + out.angle_min_rad + i * out.angle_increment_rad;
    double r = plan_.castRay_m(origin, a, params_.max_range_m);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    for (const auto& t : targets) {
      const Eigen::Vector2d oc = origin - t.center_m;
      const double b = oc.dot(d), c = oc.squaredNorm() - t.radius_m * t.radius_m;
      const double disc = b * b - c;
      if (c <= 0 || disc < 0) continue;
      const double hit = -b - std::sqrt(disc);
      if (hit >= 0 && hit < r) r = hit;
    }
    if (std::isfinite(r)) {
      r = std::max(0.0, r + params_.range_sigma_m * unit_(rng_));
      if (r > params_.max_range_m) r = inf;
    }
    out.ranges_m[i] = r;
  }
  return out;
}

}  // namespace apprentice::sim::home
