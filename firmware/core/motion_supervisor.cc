#include "firmware/core/motion_supervisor.h"

#include <math.h>

#include "firmware/core/ik.h"
#include "firmware/core/scheduler.h"
#include "firmware/core/workspace.h"

namespace apprentice::fw {

namespace {
constexpr double kDt_s = 1.0 / Scheduler::kTickRateHz;
bool finite(float v) { return isfinite(v); }
}  // namespace

void MotionSupervisor::init() {
  servo_.configure(ServoGains::ur5(), arm_.tauMax());
  q_ref_ = arm_.q();
  qd_ref_.setZero();
}

bool MotionSupervisor::moving() const {
  return motion_ == apprentice_link_MotionState_MOTION_JOINT_MOVE ||
         motion_ == apprentice_link_MotionState_MOTION_CARTESIAN_MOVE ||
         motion_ == apprentice_link_MotionState_MOTION_TELEOP;
}

CommandResult MotionSupervisor::startJointMove(uint32_t seq, const apprentice_link_JointMove& m, double now_s) {
  if (m.position_rad_count != kJoints)
    return refused(apprentice_link_Result_RESULT_INVALID, "joint move needs 6 positions");
  Vector6d target;
  for (int i = 0; i < kJoints; ++i) {
    if (!finite(m.position_rad[i]))
      return refused(apprentice_link_Result_RESULT_INVALID, "joint target is not finite");
    target[i] = m.position_rad[i];
    if (target[i] < arm_.qMin()[i] + kJointLimitMargin_rad || target[i] > arm_.qMax()[i] - kJointLimitMargin_rad)
      return refused(apprentice_link_Result_RESULT_INVALID, "joint target outside limits");
  }
  const double vs = m.max_velocity_scale == 0.0f ? params_.get(Param::kJointVelScale) : m.max_velocity_scale;
  const double as = m.max_acceleration_scale == 0.0f ? 0.5 : m.max_acceleration_scale;
  if (!(vs > 0.0 && vs <= 1.0) || !(as > 0.0 && as <= 1.0))
    return refused(apprentice_link_Result_RESULT_INVALID, "scales must be in (0, 1]");
  // The end pose must be inside the workspace (the path is checked while moving).
  Kinematics k;
  forwardKinematics(model_, target, k);
  if (!insideWorkspace(params_, k.tool.translation(), 0.0))
    return refused(apprentice_link_Result_RESULT_UNREACHABLE, "joint target puts the tool outside the workspace");
  motion_seq_ = seq;
  if (!joint_traj_.plan(q_ref_, target, arm_.vMax() * vs, arm_.aMax() * as)) {
    motion_result_ = apprentice_link_Result_RESULT_OK;
    motion_ = apprentice_link_MotionState_MOTION_IDLE;
    return accepted("already there");
  }
  motion_t0_s_ = now_s;
  motion_ = apprentice_link_MotionState_MOTION_JOINT_MOVE;
  return accepted();
}

CommandResult MotionSupervisor::startCartesianMove(uint32_t seq, const apprentice_link_CartesianMove& m,
                                                   double now_s) {
  const auto& t = m.target;
  const double vals[] = {t.x_m, t.y_m, t.z_m, t.qw, t.qx, t.qy, t.qz, m.max_velocity_m_s,
                         m.max_acceleration_m_s2};
  for (double v : vals)
    if (!isfinite(v)) return refused(apprentice_link_Result_RESULT_INVALID, "pose is not finite");
  Eigen::Quaterniond qt(t.qw, t.qx, t.qy, t.qz);
  if (fabs(qt.norm() - 1.0) > 0.01)
    return refused(apprentice_link_Result_RESULT_INVALID, "quaternion is not unit length");
  qt.normalize();
  const double v = m.max_velocity_m_s == 0.0f ? params_.get(Param::kCartVel_m_s) : m.max_velocity_m_s;
  const double a = m.max_acceleration_m_s2 == 0.0f ? params_.get(Param::kCartAcc_m_s2) : m.max_acceleration_m_s2;
  if (!(v > 0.0 && v <= 1.0) || !(a > 0.0 && a <= 3.0))
    return refused(apprentice_link_Result_RESULT_INVALID, "speed must be in (0, 1] m/s, acceleration in (0, 3]");
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = qt.toRotationMatrix();
  target.translation() = Eigen::Vector3d(t.x_m, t.y_m, t.z_m);
  if (!insideWorkspace(params_, target.translation(), 0.0))
    return refused(apprentice_link_Result_RESULT_UNREACHABLE, "target outside the workspace");
  // Start from where the reference is now, not from the sensed pose, so a move chains
  // smoothly from a hold.
  Kinematics k;
  forwardKinematics(model_, q_ref_, k);
  CartesianTrajectory plan;
  if (!plan.plan(k.tool, target, v, a, 1.0, 2.0)) {
    motion_seq_ = seq;
    motion_result_ = apprentice_link_Result_RESULT_OK;
    return accepted("already there");
  }
  // The whole line must be solvable within joint limits, without branch flips.
  constexpr int kChecks = 24;
  Vector6d q = q_ref_;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Vector6d twist;
  const double T = plan.profile().duration_s();
  for (int i = 1; i <= kChecks; ++i) {
    plan.sample(T * i / kChecks, pose, twist);
    const Vector6d before = q;
    IkResult r = solveIk(model_, pose, arm_.qMin(), arm_.qMax(), q);
    if (!r.converged || r.position_error_m > 1e-4 || (q - before).cwiseAbs().maxCoeff() > 0.6)
      return refused(apprentice_link_Result_RESULT_UNREACHABLE, "no joint solution along the line");
  }
  cart_traj_ = plan;
  motion_seq_ = seq;
  motion_t0_s_ = now_s;
  motion_ = apprentice_link_MotionState_MOTION_CARTESIAN_MOVE;
  return accepted();
}

void MotionSupervisor::startTeleop(uint32_t seq) {
  motion_seq_ = seq;
  motion_ = apprentice_link_MotionState_MOTION_TELEOP;
}

void MotionSupervisor::endTeleop(apprentice_link_Result result) {
  if (motion_ != apprentice_link_MotionState_MOTION_TELEOP) return;
  motion_ = apprentice_link_MotionState_MOTION_IDLE;
  motion_result_ = result;
  qd_ref_.setZero();
}

void MotionSupervisor::stop(double now_s) {
  if (motion_ == apprentice_link_MotionState_MOTION_TELEOP) {
    motion_ = apprentice_link_MotionState_MOTION_IDLE;
    motion_result_ = apprentice_link_Result_RESULT_STOPPED;
  }
  if (motion_ == apprentice_link_MotionState_MOTION_JOINT_MOVE ||
      motion_ == apprentice_link_MotionState_MOTION_CARTESIAN_MOVE)
    controlledStop(apprentice_link_Result_RESULT_STOPPED, now_s);
}

void MotionSupervisor::onFault(double now_s) {
  if (motion_ == apprentice_link_MotionState_MOTION_JOINT_MOVE ||
      motion_ == apprentice_link_MotionState_MOTION_CARTESIAN_MOVE)
    controlledStop(apprentice_link_Result_RESULT_STOPPED, now_s);
  if (motion_ == apprentice_link_MotionState_MOTION_TELEOP) {
    q_ref_ = arm_.q();  // hold where the arm is
    qd_ref_.setZero();
    motion_ = apprentice_link_MotionState_MOTION_IDLE;
    motion_result_ = apprentice_link_Result_RESULT_STOPPED;
  }
}

void MotionSupervisor::estop() {
  if (motion_ != apprentice_link_MotionState_MOTION_IDLE) motion_result_ = apprentice_link_Result_RESULT_STOPPED;
  motion_ = apprentice_link_MotionState_MOTION_ESTOP;
  holdAtSensed();
}

bool MotionSupervisor::reset() {
  if (stopping()) return false;
  motion_ = apprentice_link_MotionState_MOTION_IDLE;
  holdAtSensed();
  return true;
}

void MotionSupervisor::holdSensed() {
  if (motion_ != apprentice_link_MotionState_MOTION_IDLE && motion_ != apprentice_link_MotionState_MOTION_FAULT &&
      motion_ != apprentice_link_MotionState_MOTION_ESTOP) {
    motion_result_ = apprentice_link_Result_RESULT_STOPPED;
    motion_ = apprentice_link_MotionState_MOTION_IDLE;
  }
  holdAtSensed();
}

void MotionSupervisor::holdAtSensed() {
  q_ref_ = arm_.q();
  qd_ref_.setZero();
  servo_.reset();
}

void MotionSupervisor::controlledStop(apprentice_link_Result result, double now_s) {
  const double t = now_s - motion_t0_s_;
  if (motion_ == apprentice_link_MotionState_MOTION_JOINT_MOVE) joint_traj_.profile().brake(t);
  else if (motion_ == apprentice_link_MotionState_MOTION_CARTESIAN_MOVE) cart_traj_.profile().brake(t);
  else return;
  stopping_from_ = motion_;
  stop_result_ = result;
  motion_ = apprentice_link_MotionState_MOTION_STOPPING;
}

bool MotionSupervisor::update(double now_s, double& tracking_error_m) {
  const apprentice_link_MotionState kind =
      motion_ == apprentice_link_MotionState_MOTION_STOPPING ? stopping_from_ : motion_;
  if (kind != apprentice_link_MotionState_MOTION_JOINT_MOVE && kind != apprentice_link_MotionState_MOTION_CARTESIAN_MOVE) {
    qd_ref_.setZero();
    return true;
  }
  const double t = now_s - motion_t0_s_;
  bool done;
  if (kind == apprentice_link_MotionState_MOTION_JOINT_MOVE) {
    joint_traj_.sample(t, q_ref_, qd_ref_);
    done = t >= joint_traj_.profile().duration_s();
  } else {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Vector6d twist;
    cart_traj_.sample(t, pose, twist);
    Vector6d q = q_ref_;
    IkOptions opt;
    opt.max_iterations = 4;
    const IkResult r = solveIk(model_, pose, arm_.qMin(), arm_.qMax(), q, opt);
    if (r.position_error_m > 0.002 || r.orientation_error_rad > 0.02) {
      tracking_error_m = r.position_error_m;
      qd_ref_.setZero();
      motion_ = apprentice_link_MotionState_MOTION_IDLE;
      motion_result_ = apprentice_link_Result_RESULT_STOPPED;
      return false;
    }
    qd_ref_ = (q - q_ref_) / kDt_s;
    q_ref_ = q;
    done = t >= cart_traj_.profile().duration_s();
  }
  if (done) {
    qd_ref_.setZero();
    motion_result_ = motion_ == apprentice_link_MotionState_MOTION_STOPPING ? stop_result_ : apprentice_link_Result_RESULT_OK;
    motion_ = apprentice_link_MotionState_MOTION_IDLE;
  }
  return true;
}

const Vector6d& MotionSupervisor::servo(double dt_s) {
  const Vector6d g = gravityTorques(model_, arm_.q());
  tau_ = servo_.update(arm_.q(), arm_.qd(), q_ref_, qd_ref_, g, dt_s, params_.get(Param::kServoKpScale),
                       params_.get(Param::kServoKdScale));
  return tau_;
}

}  // namespace apprentice::fw
