// The simulated differential-drive base of the service robot (a PowerBot-like base, thesis
// 5.2.1): kinematic, with speed and acceleration limits, wheel encoders that see slip and
// noise, and a bump stop: the base stops at contact with a wall or furniture and never passes
// through one.
#pragma once
#include <cstdint>
#include <random>

#include "sim/home/floor_plan.h"

namespace apprentice::sim::home {

/// The base's build and limits, and its encoders' errors.
struct BaseParams {
  double radius_m = 0.3;            ///< footprint, a circle round the wheel axle's centre
  double wheel_radius_m = 0.1;      ///< nominal wheel radius (what odometry assumes)
  double track_m = 0.5;             ///< distance between the wheels
  double max_speed_mps = 0.7;       ///< forward or backward
  double max_turn_rate_radps = 1.5;
  double max_accel_mps2 = 0.8;
  double max_turn_accel_radps2 = 3.0;
  int ticks_per_rev = 2048;         ///< encoder counts per wheel revolution
  /// Fixed error of each wheel's true radius against the nominal (fraction; e.g. +0.003 is a
  /// wheel 0.3 % larger than odometry thinks): a systematic odometry error.
  double left_radius_error = 0.002;
  double right_radius_error = -0.002;
  /// Random slip: each step, each wheel's turning differs from the ground it covers by this
  /// fraction (standard deviation) of the distance covered. Draws are independent per step.
  double slip_sigma = 0.02;
};

/// Encoder counts, as a wheel encoder reports them (they wrap like a 32-bit counter).
struct EncoderReading {
  int32_t left_ticks = 0;
  int32_t right_ticks = 0;
};

/// The running base: its true pose (for the simulator and for scoring only), its velocities and
/// its encoders.
class DiffDriveBase {
 public:
  /// Places the base at `start` on `plan`. Throws Error when the footprint does not fit there or
  /// the parameters are not positive.
  DiffDriveBase(const FloorPlan& plan, const Pose2& start, const BaseParams& params, uint64_t seed);

  /// Advances by dt_s towards the commanded velocities within the limits. When the footprint
  /// would touch an obstacle, the base stops at contact (forward speed zero, bumped() true) at
  /// the last free position of the step; it may still turn on the spot, its footprint being
  /// round, and drive away from the contact.
  void step(double dt_s, double command_speed_mps, double command_turn_rate_radps);

  /// The encoders' counts.
  EncoderReading encoders() const { return {left_ticks_, right_ticks_}; }
  /// True pose. Ground truth: the robot's own estimate never reads it.
  const Pose2& truePose() const { return pose_; }
  double speed_mps() const { return v_; }            ///< current forward speed
  double turnRate_radps() const { return w_; }       ///< current turn rate
  /// True when the last step ended at a contact (the bump stop fired).
  bool bumped() const { return bumped_; }
  /// How many steps ended at a contact since the start.
  int bumpCount() const { return bump_count_; }
  const BaseParams& params() const { return params_; }

 private:
  bool fits(const Eigen::Vector2d& p) const { return plan_.clearance_m(p) > params_.radius_m; }

  const FloorPlan& plan_;
  BaseParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_{0.0, 1.0};
  Pose2 pose_;
  double v_ = 0, w_ = 0;
  double left_rad_ = 0, right_rad_ = 0;  // wheel angles, exact
  int32_t left_ticks_ = 0, right_ticks_ = 0;
  bool bumped_ = false;
  int bump_count_ = 0;
};

}  // namespace apprentice::sim::home
