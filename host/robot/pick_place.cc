#include "host/robot/pick_place.h"

#include <cmath>

#include "common/error.h"

namespace apprentice::robot {

namespace {
constexpr double kOpenWidth_m = 0.085;
}

Eigen::Isometry3d toIsometry(const sim::Pose3& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.qw(), p.qx(), p.qy(), p.qz()).normalized().toRotationMatrix();
  T.translation() << p.position_m().x(), p.position_m().y(), p.position_m().z();
  return T;
}

sim::Pose3 toPose3(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  sim::Pose3 p;
  p.mutable_position_m()->set_x(X.translation().x());
  p.mutable_position_m()->set_y(X.translation().y());
  p.mutable_position_m()->set_z(X.translation().z());
  p.set_qw(q.w());
  p.set_qx(q.x());
  p.set_qy(q.y());
  p.set_qz(q.z());
  return p;
}

double yawOf(const Eigen::Isometry3d& T) {
  return std::atan2(T.linear()(1, 0), T.linear()(0, 0));
}

Eigen::Isometry3d standingPose(const TablePose& at, double bottom_z_m, double height_m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(at.theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() << at.x_m, at.y_m, bottom_z_m + height_m / 2;
  return X;
}

Eigen::Isometry3d graspPose(const sim::SceneObject& obj, const Eigen::Isometry3d& pose,
                            const PickPlaceOptions& o) {
  // Jaws close along the object's narrower horizontal axis (a cylinder: any).
  const double sx = obj.size_m().x();
  const double sy = obj.shape() == sim::SceneObject::SHAPE_CYLINDER ? sx : obj.size_m().y();
  const double width = std::min(sx, sy);
  if (width > kOpenWidth_m - 0.01)
    throw Error("object '" + obj.name() + "' is " + std::to_string(width) +
                " m wide: it does not fit between the open jaws (0.085 m)");
  Eigen::Vector3d jaw = sx <= sy ? pose.linear().col(0) : pose.linear().col(1);
  jaw.z() = 0.0;
  if (jaw.norm() < 1e-6) throw Error("object '" + obj.name() + "' is not standing upright");
  jaw.normalize();
  // At home the jaws point along +x of the base; of the two directions choose the one the
  // wrist reaches with the smaller turn.
  if (jaw.x() < 0.0) jaw = -jaw;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = toolDown(jaw);
  const double top = pose.translation().z() + obj.size_m().z() / 2;
  const double depth = std::min(o.grasp_depth_m, obj.size_m().z() / 2);
  T.translation() << pose.translation().x(), pose.translation().y(), top - depth;
  return T;
}

Eigen::Isometry3d PickPlace::pick(const sim::SceneObject& obj, const Eigen::Isometry3d& pose) {
  const Eigen::Isometry3d grasp = graspPose(obj, pose, opt_);
  Eigen::Isometry3d above = grasp;
  above.translation().z() += opt_.approach_height_m;
  MoveOptions mo;
  mo.speed_m_s = opt_.speed_m_s;
  robot_.openGripper();
  robot_.moveTool(above, mo);
  MoveOptions slow = mo;
  slow.speed_m_s = std::min(0.1, opt_.speed_m_s);
  robot_.moveTool(grasp, slow);
  if (!robot_.closeGripper(opt_.grip_force_n))
    throw Error("gripper closed on nothing: '" + obj.name() + "' is not where it was seen");
  robot_.moveTool(above, slow);
  return grasp;
}

void PickPlace::place(const sim::SceneObject& obj, const Eigen::Isometry3d& object_at_grasp,
                      const Eigen::Isometry3d& tcp_at_grasp, const TablePose& target,
                      double table_z_m) {
  // Where the object must be, then the TCP that carries it there (the object keeps its pose
  // relative to the jaws).
  const Eigen::Isometry3d goal = standingPose(target, table_z_m + opt_.place_clearance_m, obj.size_m().z());
  // Keep the object's tilt as grasped; only its yaw and position change.
  const Eigen::Isometry3d tcp_in_object = object_at_grasp.inverse() * tcp_at_grasp;
  Eigen::Isometry3d tcp = goal * tcp_in_object;
  // The object is symmetric under a half turn: pick the wrist turn nearest to the grasp's.
  Eigen::Isometry3d alt = goal * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()) * tcp_in_object;
  const double turn = std::abs(Eigen::AngleAxisd(tcp.linear() * tcp_at_grasp.linear().transpose()).angle());
  const double alt_turn = std::abs(Eigen::AngleAxisd(alt.linear() * tcp_at_grasp.linear().transpose()).angle());
  if (alt_turn < turn) tcp = alt;
  Eigen::Isometry3d above = tcp;
  above.translation().z() += opt_.approach_height_m;
  MoveOptions mo;
  mo.speed_m_s = opt_.speed_m_s;
  MoveOptions slow = mo;
  slow.speed_m_s = std::min(0.1, opt_.speed_m_s);
  robot_.moveTool(above, mo);
  robot_.moveTool(tcp, slow);
  robot_.openGripper();
  robot_.moveTool(above, slow);
}

}  // namespace apprentice::robot
