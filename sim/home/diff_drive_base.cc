#include "sim/home/diff_drive_base.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace apprentice::sim::home {
namespace {
double approach(double current, double target, double max_change) {
  return current + std::clamp(target - current, -max_change, max_change);
}
}  // namespace

DiffDriveBase::DiffDriveBase(const FloorPlan& plan, const Pose2& start, const BaseParams& params,
                             uint64_t seed)
    : plan_(plan), params_(params), rng_(seed), pose_(start) {
  for (double v : {params.radius_m, params.wheel_radius_m, params.track_m, params.max_speed_mps,
                   params.max_turn_rate_radps, params.max_accel_mps2, params.max_turn_accel_radps2})
    if (!(v > 0)) throw Error("base: sizes, speeds and accelerations must be > 0");
  if (params.ticks_per_rev <= 0) throw Error("base: ticks_per_rev must be > 0");
  if (params.slip_sigma < 0) throw Error("base: slip_sigma must be >= 0");
  if (!fits(start.position_m()))
    throw Error("base: the footprint (radius " + std::to_string(params.radius_m) +
                " m) does not fit at the start, it touches " + plan.nearestObstacle(start.position_m()));
}

void DiffDriveBase::step(double dt_s, double cmd_v, double cmd_w) {
  if (!(dt_s > 0)) return;
  if (!std::isfinite(cmd_v)) cmd_v = 0;
  if (!std::isfinite(cmd_w)) cmd_w = 0;
  cmd_v = std::clamp(cmd_v, -params_.max_speed_mps, params_.max_speed_mps);
  cmd_w = std::clamp(cmd_w, -params_.max_turn_rate_radps, params_.max_turn_rate_radps);
  v_ = approach(v_, cmd_v, params_.max_accel_mps2 * dt_s);
  w_ = approach(w_, cmd_w, params_.max_turn_accel_radps2 * dt_s);
  bumped_ = false;

  // Integrate in sub-steps of at most 1 cm so that no step can jump a wall (walls are thicker).
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(v_) * dt_s / 0.01)));
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) {
    const double ds = v_ * h, dth = w_ * h;
    const double mid = pose_.theta_rad + dth / 2;
    Eigen::Vector2d next = pose_.position_m() + ds * Eigen::Vector2d(std::cos(mid), std::sin(mid));
    double frac = 1.0;
    if (!fits(next)) {
      // Bump stop: find the contact by bisection and stay on the free side.
      double lo = 0, hi = 1;
      for (int k = 0; k < 20; ++k) {
        const double m = (lo + hi) / 2;
        (fits(pose_.position_m() + m * (next - pose_.position_m())) ? lo : hi) = m;
      }
      frac = lo;
      next = pose_.position_m() + lo * (next - pose_.position_m());
      bumped_ = true;
    }
    const double moved = ds * frac;
    // The footprint is round: turning on the spot never touches anything, only the translation
    // stops at the contact.
    const double turned = dth;
    pose_.x_m = next.x();
    pose_.y_m = next.y();
    pose_.theta_rad = wrapToPi_rad(pose_.theta_rad + turned);
    // Wheels: ground distance per wheel, turned by the true (slightly wrong) radius, plus slip.
    const double dl = moved - turned * params_.track_m / 2;
    const double dr = moved + turned * params_.track_m / 2;
    const double sl = params_.slip_sigma * unit_(rng_), sr = params_.slip_sigma * unit_(rng_);
    left_rad_ += dl * (1 + sl) / (params_.wheel_radius_m * (1 + params_.left_radius_error));
    right_rad_ += dr * (1 + sr) / (params_.wheel_radius_m * (1 + params_.right_radius_error));
    if (bumped_) break;
  }
  if (bumped_) {
    v_ = 0;
    ++bump_count_;
  }
  const double ticks_per_rad = params_.ticks_per_rev / (2 * M_PI);
  left_ticks_ = static_cast<int32_t>(static_cast<int64_t>(std::floor(left_rad_ * ticks_per_rad)));
  right_ticks_ = static_cast<int32_t>(static_cast<int64_t>(std::floor(right_rad_ * ticks_per_rad)));
}

}  // namespace apprentice::sim::home
