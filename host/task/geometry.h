// Table-plane geometry for task planning (section 5.3.2): poses of boxes standing on the
// table, 2-D footprint overlap and 3-D sphere-box tests.
#pragma once
#include <Eigen/Core>

namespace apprentice::task {

/// A pose on the table plane.
struct Pose2 {
  double x_m = 0;      ///< metres
  double y_m = 0;      ///< metres
  double theta_rad = 0;  ///< rotation about the vertical, radians
};

/// Wraps an angle to (-pi, pi].
double wrapAngle_rad(double a_rad);
/// Wraps an angle to (-180, 180].
double wrapAngle_deg(double a_deg);
double degToRad(double deg);
double radToDeg(double rad);

/// Maps a point from the frame of `pose` into the world (table) frame.
Eigen::Vector2d toWorld(const Pose2& pose, const Eigen::Vector2d& local_m);

/// True when two footprints (rectangles of full sides size_a_m / size_b_m centred at the poses)
/// share interior area. Separating-axis test in double precision; touching edges do not count.
bool footprintsOverlap(const Pose2& a, const Eigen::Vector2d& size_a_m, const Pose2& b,
                       const Eigen::Vector2d& size_b_m);

/// True when a sphere (centre in the world frame, z up from the table) intersects the box
/// standing on the table with footprint size_m at pose and the given height (section 5.3.2).
bool sphereIntersectsBox(const Eigen::Vector3d& centre_m, double radius_m, const Pose2& box,
                         const Eigen::Vector2d& size_m, double height_m);

}  // namespace apprentice::task
