// Table-top pick and place of a box or cylinder standing on the table: a top-down grasp with
// the jaws across the object's narrower side, approach and retreat along the vertical.
#pragma once
#include <Eigen/Geometry>
#include <string>

#include "host/robot/robot.h"
#include "proto/sim.pb.h"

namespace apprentice::robot {

/// Where an object should go: centre on the table at (x, y), yaw theta about the vertical.
struct TablePose {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

struct PickPlaceOptions {
  double approach_height_m = 0.12;  ///< above the grasp point, for approach and retreat
  double grasp_depth_m = 0.025;     ///< how far below the object's top the pads' centre goes
  double grip_force_n = 40.0;
  double speed_m_s = 0.25;
  double place_clearance_m = 0.003; ///< object released this far above the table
};

/// Object pose as an isometry (from the simulator's ground truth).
Eigen::Isometry3d toIsometry(const sim::Pose3& p);
/// And back (quaternion with w >= 0).
sim::Pose3 toPose3(const Eigen::Isometry3d& X);
/// Yaw (rad) of a pose's x axis about the vertical.
double yawOf(const Eigen::Isometry3d& T);
/// The pose of an upright object of height_m whose bottom is at bottom_z_m, at `at` on the
/// table.
Eigen::Isometry3d standingPose(const TablePose& at, double bottom_z_m, double height_m);

/// TCP pose that grasps `object` (size from its SceneObject) standing at `pose`; jaws close
/// across the narrower horizontal side, wrist turned as little as possible from home.
/// Throws apprentice::Error when the object does not fit between the open jaws.
Eigen::Isometry3d graspPose(const sim::SceneObject& object, const Eigen::Isometry3d& pose,
                            const PickPlaceOptions& o = {});

class PickPlace {
 public:
  PickPlace(Robot& robot, const PickPlaceOptions& o = {}) : robot_(robot), opt_(o) {}

  /// Picks `object` standing at `pose`: open, approach, descend, close, lift. Returns the
  /// TCP pose at the grasp. Throws if the gripper closed on nothing.
  Eigen::Isometry3d pick(const sim::SceneObject& object, const Eigen::Isometry3d& pose);
  /// Places the held object so that its centre ends at `target` on the table, given where
  /// the object was (object_at_grasp) when the TCP was at tcp_at_grasp: descend, open,
  /// retreat.
  void place(const sim::SceneObject& object, const Eigen::Isometry3d& object_at_grasp,
             const Eigen::Isometry3d& tcp_at_grasp, const TablePose& target, double table_z_m);

 private:
  Robot& robot_;
  PickPlaceOptions opt_;
};

}  // namespace apprentice::robot
