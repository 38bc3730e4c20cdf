#include "host/robot/robot.h"

#include <cctype>

#include "common/error.h"

namespace apprentice::robot {

Eigen::Matrix3d toolDown(const Eigen::Vector3d& jaw_dir) {
  Eigen::Vector3d y(jaw_dir.x(), jaw_dir.y(), 0.0);
  if (y.norm() < 1e-9) throw Error("jaw direction must have a horizontal component");
  y.normalize();
  const Eigen::Vector3d z(0, 0, -1);
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

Eigen::Isometry3d toIsometry(const link::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.qw(), p.qx(), p.qy(), p.qz()).normalized().toRotationMatrix();
  T.translation() << p.x_m(), p.y_m(), p.z_m();
  return T;
}

link::Pose toLinkPose(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  link::Pose p;
  p.set_x_m(T.translation().x());
  p.set_y_m(T.translation().y());
  p.set_z_m(T.translation().z());
  p.set_qw(q.w());
  p.set_qx(q.x());
  p.set_qy(q.y());
  p.set_qz(q.z());
  return p;
}

std::string resultName(link::Result r) {
  std::string n = link::Result_Name(r);
  if (n.rfind("RESULT_", 0) == 0) n = n.substr(7);
  for (auto& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return n;
}

Robot::Robot(link::LinkClient& client, unsigned telemetry_hz) : client_(client) {
  link::Envelope env;
  env.mutable_telemetry_config()->set_telemetry_hz(telemetry_hz);
  commandOk(env, "telemetry configuration");
}

uint32_t Robot::commandOk(const link::Envelope& env, const std::string& what) {
  // command() sends with the next seq; we learn it from the ack.
  const link::CommandAck ack = client_.command(env);
  if (ack.result() != link::RESULT_OK)
    throw Error(what + " refused by the firmware: " + resultName(ack.result()) +
                (ack.detail().empty() ? "" : " (" + ack.detail() + ")"));
  return ack.command_seq();
}

link::Telemetry Robot::telemetry(double timeout_s) {
  if (auto t = client_.latestTelemetry()) return *t;
  return client_.waitTelemetry([](const link::Telemetry&) { return true; }, timeout_s,
                               "first telemetry");
}

void Robot::waitMotion(uint32_t seq, double timeout_s, const std::string& what) {
  const link::Telemetry t = client_.waitTelemetry(
      [seq](const link::Telemetry& t) {
        return t.motion_seq() == seq && (t.motion() == link::MOTION_IDLE ||
                                         t.motion() == link::MOTION_FAULT ||
                                         t.motion() == link::MOTION_ESTOP);
      },
      timeout_s, what + " to finish");
  if (t.motion() != link::MOTION_IDLE || t.motion_result() != link::RESULT_OK) {
    std::string why = resultName(t.motion_result());
    if (auto f = client_.latestFault()) why += ": " + f->detail();
    throw Error(what + " did not complete (" + why + ")");
  }
}

void Robot::waitGripper(uint32_t seq, double timeout_s) {
  client_.waitTelemetry(
      [seq](const link::Telemetry& t) { return t.gripper_seq() == seq && !t.gripper().moving(); },
      timeout_s, "gripper to settle");
}

void Robot::moveJoints(const Joints& q, const MoveOptions& o) {
  link::Envelope env;
  auto* m = env.mutable_joint_move();
  for (double v : q) m->add_position_rad(static_cast<float>(v));
  m->set_max_velocity_scale(static_cast<float>(o.velocity_scale));
  waitMotion(commandOk(env, "joint move"), o.timeout_s, "joint move");
}

void Robot::moveTool(const Eigen::Isometry3d& pose, const MoveOptions& o) {
  link::Envelope env;
  auto* m = env.mutable_cartesian_move();
  *m->mutable_target() = toLinkPose(pose);
  m->set_max_velocity_m_s(static_cast<float>(o.speed_m_s));
  waitMotion(commandOk(env, "Cartesian move"), o.timeout_s, "Cartesian move");
}

void Robot::openGripper(double timeout_s) {
  link::Envelope env;
  env.mutable_gripper()->set_mode(link::GripperCommand::MODE_OPEN);
  waitGripper(commandOk(env, "gripper open"), timeout_s);
}

bool Robot::closeGripper(double force_n, double timeout_s) {
  link::Envelope env;
  env.mutable_gripper()->set_mode(link::GripperCommand::MODE_CLOSE);
  env.mutable_gripper()->set_force_n(static_cast<float>(force_n));
  const uint32_t seq = commandOk(env, "gripper close");
  waitGripper(seq, timeout_s);
  return telemetry().gripper().contact();
}

void Robot::gripperWidth(double width_m, double timeout_s) {
  link::Envelope env;
  env.mutable_gripper()->set_mode(link::GripperCommand::MODE_POSITION);
  env.mutable_gripper()->set_width_m(static_cast<float>(width_m));
  waitGripper(commandOk(env, "gripper position"), timeout_s);
}

}  // namespace apprentice::robot
