// Object positions from several detections (section 6.4): each detection is a ray from where the
// camera was along the bearing it saw the object at; the position is the point nearest to all
// rays in the least-squares sense.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "host/mapping/pose2.h"

namespace apprentice::mapping {

/// A bearing ray in the map frame.
struct BearingRay {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  ///< where the camera was, metres
  double bearing_rad = 0;  ///< direction, counter-clockwise from the map's x axis, radians
};

/// The ray of a detection: from the robot's position (the camera sits on the base's vertical
/// axis) along the robot's heading plus the bearing seen relative to it.
BearingRay rayOfDetection(const Pose2& robot_pose, double bearing_in_robot_rad);

/// Limits of triangulation.
struct TriangulationParams {
  /// Rays closer than this to parallel (as lines) fix no position. Some pair of rays must
  /// cross at least this angle. Radians, in (0, pi/2].
  double min_crossing_angle_rad = 5.0 * M_PI / 180.0;
};

/// The outcome of a triangulation.
struct Triangulation {
  bool valid = false;    ///< false when the rays fix no position; `reason` says why
  std::string reason;    ///< why not valid; empty when valid
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< the estimate, metres (when valid)
  double rms_miss_m = 0;           ///< RMS distance from the estimate to the rays, metres
  double widest_crossing_rad = 0;  ///< largest angle between two rays (as lines), radians
  int rays = 0;                    ///< how many rays were used
};

/// The least-squares intersection of the rays: the point minimising the sum of squared
/// perpendicular distances to their lines, sum_i (I - d_i d_i^T) (p - o_i) = 0. Not valid (with
/// a reason) for fewer than two rays, when no pair crosses at min_crossing_angle_rad or more,
/// or when the point lies behind a camera (the rays diverge). Throws Error on a non-finite ray
/// or bad parameters.
Triangulation triangulate(const std::vector<BearingRay>& rays, const TriangulationParams& params = {});

}  // namespace apprentice::mapping
