// Poses of the mobile base on the floor plane, in the map frame: x, y in metres, heading
// counter-clockwise from the map's x axis.
#pragma once
#include <string>

#include <Eigen/Core>

namespace apprentice::mapping {

/// A pose of the robot base on the floor, in the map frame.
struct Pose2 {
  double x_m = 0;        ///< metres
  double y_m = 0;        ///< metres
  double theta_rad = 0;  ///< heading, counter-clockwise from the map's x axis, radians

  /// The position part.
  Eigen::Vector2d position_m() const { return {x_m, y_m}; }
};

/// Wraps an angle to [-pi, pi].
double wrapToPi_rad(double angle_rad);

/// Euclidean distance between the positions of two poses (headings ignored), metres.
double distance_m(const Pose2& a, const Pose2& b);

/// Throws Error naming `what` and the offending field when a coordinate of the pose is NaN or
/// infinite, e.g. "trajectory sample 4: pose y_m is nan".
void requireFinite(const Pose2& pose, const std::string& what);

}  // namespace apprentice::mapping
