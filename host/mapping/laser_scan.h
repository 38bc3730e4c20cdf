// What the host knows of the base's sensors: one laser scan and the wheel encoders' counts, and
// odometry from those counts. The robot's own pose estimate starts from these, never from the
// simulator's truth.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "host/mapping/pose2.h"

namespace apprentice::mapping {

/// One scan of a 2-D laser scanner mounted on the base's axis, `mount_forward_m` ahead of its
/// centre, looking the way the base looks. Beam i points along angle_min_rad + i *
/// angle_increment_rad relative to the base's heading; a beam that hit nothing reads +infinity
/// (or any value above max_range_m), a beam without a reading NaN.
struct LaserScan {
  double angle_min_rad = 0;
  double angle_increment_rad = 0;
  double max_range_m = 0;
  double mount_forward_m = 0;
  std::vector<double> ranges_m;
};

/// The scan's endpoints in the base frame (x forward, y left), metres: only beams that hit
/// something in [min_range_m, max_range_m], every `stride`-th beam.
std::vector<Eigen::Vector2d> scanEndpoints(const LaserScan& scan, int stride = 1,
                                           double min_range_m = 0.05);

/// Marks the beams that end within `radius_m` of a point of the base frame (the person, from the
/// person detector) as no reading (NaN): the person is not part of the map, and their legs
/// moving with the robot would drag scan matching along. Returns how many beams were marked.
int maskAround(LaserScan& scan, const Eigen::Vector2d& point_base_m, double radius_m);

/// The composition a ⊕ b: b expressed in a's frame, brought to the frame a is in.
Pose2 compose(const Pose2& a, const Pose2& b);
/// The pose of b seen from a: inverse(a) ⊕ b.
Pose2 between(const Pose2& a, const Pose2& b);
/// A point of a's frame in the frame a is in.
Eigen::Vector2d transformPoint(const Pose2& a, const Eigen::Vector2d& p);

/// The base's build as odometry assumes it.
struct OdometryParams {
  double wheel_radius_m = 0.1;
  double track_m = 0.5;   ///< distance between the wheels
  int ticks_per_rev = 2048;
};

/// Dead reckoning from wheel-encoder counts (midpoint integration). Counter wrap-around of the
/// 32-bit counts is handled.
class WheelOdometry {
 public:
  /// Throws Error on non-positive parameters.
  explicit WheelOdometry(const OdometryParams& params = {});
  /// Feeds the encoders' counts; the first call only sets the reference.
  void update(int32_t left_ticks, int32_t right_ticks);
  /// Pose in the odometry frame (the pose at the first update is the origin).
  const Pose2& pose() const { return pose_; }
  /// Metres travelled (sum of |forward motion|).
  double travelled_m() const { return travelled_m_; }

 private:
  OdometryParams params_;
  bool started_ = false;
  int32_t left_ = 0, right_ = 0;
  Pose2 pose_;
  double travelled_m_ = 0;
};

}  // namespace apprentice::mapping
