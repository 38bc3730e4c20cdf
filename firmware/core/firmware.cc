#include "firmware/core/firmware.h"

#include <math.h>
#include <string.h>

#include "firmware/core/glove_sample.h"
#include "proto/schema_hash.h"

namespace apprentice::fw {

namespace {
constexpr uint32_t kParamMagic = 0x50524D31;  // "PRM1"
constexpr uint32_t kModelMagic = 0x4D444C31;  // "MDL1"
constexpr double kDt_s = 1.0 / Scheduler::kTickRateHz;
constexpr double kJointLimitMargin_rad = 0.02;
constexpr double kVelocityFaultFactor = 1.25;
constexpr uint32_t kSaturationFaultTicks = 200;
constexpr int kMaxEnvelopesPerTick = 16;

void copyText(char* dst, size_t cap, const char* src) {
  size_t n = strlen(src);
  if (n >= cap) n = cap - 1;
  memcpy(dst, src, n);
  dst[n] = '\0';
}

bool finite(float v) { return isfinite(v); }

void toPose(const Eigen::Isometry3d& T, apprentice_link_Pose& p) {
  const Eigen::Quaterniond q(T.linear());
  p.x_m = static_cast<float>(T.translation().x());
  p.y_m = static_cast<float>(T.translation().y());
  p.z_m = static_cast<float>(T.translation().z());
  p.qw = static_cast<float>(q.w());
  p.qx = static_cast<float>(q.x());
  p.qy = static_cast<float>(q.y());
  p.qz = static_cast<float>(q.z());
}
}  // namespace

FirmwareConfig defaultFirmwareConfig() {
  return {proto::kProtocolVersion, proto::kSchemaHash, proto::kFixtureSchemaHash};
}


Firmware::Firmware(const hal::Hal& hal, const FirmwareConfig& config)
    : hal_(hal),
      config_(config),
      model_(ArmModel::ur5()),
      link_(hal.link),
      sched_(hal.clock),
      param_store_(hal.store, StoreLayout::kParamsOffset, StoreLayout::kParamsSlot, kParamMagic),
      model_store_(hal.store, StoreLayout::kModelOffset, StoreLayout::kModelSlot, kModelMagic) {}

hal::Status Firmware::init() {
  for (int i = 0; i < kJoints; ++i) {
    if (hal_.arm.limits(i, limits_[i]) != hal::Status::kOk) return hal::Status::kError;
    q_min_[i] = limits_[i].position_min_rad;
    q_max_[i] = limits_[i].position_max_rad;
    v_max_[i] = limits_[i].velocity_max_rad_s;
    a_max_[i] = i < 3 ? 3.0 : 6.0;
    tau_max_[i] = limits_[i].torque_max_nm;
  }
  servo_.configure(ServoGains::ur5(), tau_max_);
  hal::GripperLimits gl;
  if (hal_.gripper.limits(gl) == hal::Status::kOk) gripper_.configure(gl);
  params_.load(param_store_);
  loadStoredFixture(false);  // a model uploaded before power-up, if any

  hal::JointState js;
  if (hal_.arm.read(js) != hal::Status::kOk) return hal::Status::kError;
  for (int i = 0; i < kJoints; ++i) {
    q_[i] = js.position_rad[i];
    qd_[i] = js.velocity_rad_s[i];
  }
  q_ref_ = q_;
  qd_ref_.setZero();
  Kinematics k;
  forwardKinematics(model_, q_, k);
  tool_ = k.tool;

  sched_.add("sense", &Firmware::taskSense, this, 1);
  sched_.add("link", &Firmware::taskLink, this, 1);
  sched_.add("control", &Firmware::taskControl, this, 1);
  sched_.add("glove", &Firmware::taskGlove, this, 1);
  telemetry_task_ = sched_.taskCount();
  sched_.add("telemetry", &Firmware::taskTelemetry, this, 0);
  last_rx_us_ = hal_.clock.micros();
  return hal::Status::kOk;
}

void Firmware::tick() { sched_.tick(); }

void Firmware::holdCurrentPosition() {
  taskSense(this);
  if (motion_ != apprentice_link_MotionState_MOTION_IDLE && motion_ != apprentice_link_MotionState_MOTION_FAULT &&
      motion_ != apprentice_link_MotionState_MOTION_ESTOP) {
    motion_result_ = apprentice_link_Result_RESULT_STOPPED;
    motion_ = apprentice_link_MotionState_MOTION_IDLE;
  }
  q_ref_ = q_;
  qd_ref_.setZero();
  servo_.reset();
  gripper_.open();
}

// ---- sensing ----------------------------------------------------------------------------

void Firmware::taskSense(void* p) {
  auto& f = *static_cast<Firmware*>(p);
  hal::JointState js;
  f.sensed_ok_ = f.hal_.arm.read(js) == hal::Status::kOk;
  if (!f.sensed_ok_) {
    f.raise(apprentice_link_FaultCode_FAULT_HAL, 0, 0.0, "arm encoder read failed");
    return;
  }
  for (int i = 0; i < kJoints; ++i) {
    f.q_[i] = js.position_rad[i];
    f.qd_[i] = js.velocity_rad_s[i];
  }
  Kinematics k;
  forwardKinematics(f.model_, f.q_, k);
  f.tool_ = k.tool;
  if (f.hal_.gripper.read(f.grip_) != hal::Status::kOk) {
    f.raise(apprentice_link_FaultCode_FAULT_HAL, 0, 0.0, "gripper read failed");
    return;
  }
  // The jaw speed is estimated from the width (a first-order filter of its differences), as
  // on a gripper that only has a position encoder; the backend's own speed is not trusted.
  if (f.grip_width_valid_) {
    const double raw = (f.grip_.width_m - f.grip_width_prev_m_) / kDt_s;
    f.grip_speed_m_s_ += 0.2 * (raw - f.grip_speed_m_s_);
  }
  f.grip_width_prev_m_ = f.grip_.width_m;
  f.grip_width_valid_ = true;
  f.grip_.velocity_m_s = f.grip_speed_m_s_;
}

// ---- link -------------------------------------------------------------------------------

void Firmware::taskLink(void* p) {
  auto& f = *static_cast<Firmware*>(p);
  for (int n = 0; n < kMaxEnvelopesPerTick && f.link_.poll(f.rx_); ++n) {
    f.noticeNewPeer();
    f.last_rx_us_ = f.hal_.clock.micros();
    f.handle(f.rx_);
  }
  f.noticeNewPeer();
}

void Firmware::noticeNewPeer() {
  if (link_.connections() == connections_seen_) return;
  // A new peer connected: it must say Hello before it is served.
  connections_seen_ = link_.connections();
  handshaken_ = false;
  sched_.setRate(telemetry_task_, 0);
  glove_stream_ = false;
}

void Firmware::ack(uint32_t seq, apprentice_link_Result r, const char* detail) {
  tx_ = apprentice_link_Envelope_init_zero;
  tx_.which_body = apprentice_link_Envelope_command_ack_tag;
  tx_.body.command_ack.command_seq = seq;
  tx_.body.command_ack.result = r;
  copyText(tx_.body.command_ack.detail, sizeof(tx_.body.command_ack.detail), detail);
  link_.send(tx_);
}

void Firmware::sendFault(apprentice_link_FaultCode code, int joint, double value,
                         const char* detail) {
  if (!handshaken_) return;
  tx_ = apprentice_link_Envelope_init_zero;
  tx_.which_body = apprentice_link_Envelope_fault_tag;
  tx_.body.fault.code = code;
  tx_.body.fault.joint = static_cast<uint32_t>(joint);
  tx_.body.fault.value = static_cast<float>(value);
  tx_.body.fault.time_us = hal_.clock.micros();
  copyText(tx_.body.fault.detail, sizeof(tx_.body.fault.detail), detail);
  link_.send(tx_);
}

void Firmware::raise(apprentice_link_FaultCode code, int joint, double value, const char* detail) {
  const uint32_t bit = 1u << code;
  if (faults_ & bit) return;  // latched already: report once
  faults_ |= bit;
  sendFault(code, joint, value, detail);
  if (motion_ == apprentice_link_MotionState_MOTION_JOINT_MOVE ||
      motion_ == apprentice_link_MotionState_MOTION_CARTESIAN_MOVE)
    controlledStop(apprentice_link_Result_RESULT_STOPPED);
  if (motion_ == apprentice_link_MotionState_MOTION_TELEOP) {
    q_ref_ = q_;  // hold where the arm is
    qd_ref_.setZero();
    motion_ = apprentice_link_MotionState_MOTION_IDLE;
    motion_result_ = apprentice_link_Result_RESULT_STOPPED;
  }
}

bool Firmware::acceptingMotion(uint32_t seq) {
  if (estop_) {
    ack(seq, apprentice_link_Result_RESULT_REJECTED, "e-stop latched: send Reset");
    return false;
  }
  if (faults_ != 0) {
    ack(seq, apprentice_link_Result_RESULT_REJECTED, "fault latched: send Reset");
    return false;
  }
  if (motion_ == apprentice_link_MotionState_MOTION_STOPPING) {
    ack(seq, apprentice_link_Result_RESULT_REJECTED, "still stopping");
    return false;
  }
  return true;
}

void Firmware::handle(const apprentice_link_Envelope& env) {
  const uint32_t seq = env.seq;
  if (env.which_body == apprentice_link_Envelope_hello_tag) {
    const auto& h = env.body.hello;
    tx_ = apprentice_link_Envelope_init_zero;
    tx_.which_body = apprentice_link_Envelope_hello_tag;
    auto& r = tx_.body.hello;
    r.protocol_version = config_.protocol_version;
    r.schema_hash = config_.schema_hash;
    copyText(r.board, sizeof(r.board), hal_.board);
    r.accepted = h.protocol_version == config_.protocol_version &&
                 h.schema_hash == config_.schema_hash;
    if (!r.accepted) {
      if (h.protocol_version != config_.protocol_version)
        copyText(r.reason, sizeof(r.reason), "refused: protocol version differs from firmware's");
      else
        copyText(r.reason, sizeof(r.reason),
                 "refused: schema hash differs: host and firmware built from different link.proto");
    }
    handshaken_ = r.accepted;
    link_.send(tx_);
    if (handshaken_) {
      const uint32_t hz = static_cast<uint32_t>(params_.get(Param::kTelemetryHz));
      sched_.setRate(telemetry_task_, hz == 0 ? 0 : Scheduler::kTickRateHz / hz);
    }
    return;
  }
  if (env.which_body == apprentice_link_Envelope_heartbeat_tag) return;
  if (!handshaken_) {
    link_.countNotHandshaken();
    ack(seq, apprentice_link_Result_RESULT_NOT_HANDSHAKEN, "say Hello first");
    return;
  }
  switch (env.which_body) {
    case apprentice_link_Envelope_joint_move_tag:
      startJointMove(seq, env.body.joint_move);
      break;
    case apprentice_link_Envelope_cartesian_move_tag:
      startCartesianMove(seq, env.body.cartesian_move);
      break;
    case apprentice_link_Envelope_gripper_tag:
      onGripper(seq, env.body.gripper);
      break;
    case apprentice_link_Envelope_stop_tag:
      if (motion_ == apprentice_link_MotionState_MOTION_TELEOP) {
        motion_ = apprentice_link_MotionState_MOTION_IDLE;
        motion_result_ = apprentice_link_Result_RESULT_STOPPED;
      }
      if (motion_ == apprentice_link_MotionState_MOTION_JOINT_MOVE ||
          motion_ == apprentice_link_MotionState_MOTION_CARTESIAN_MOVE)
        controlledStop(apprentice_link_Result_RESULT_STOPPED);
      ack(seq, apprentice_link_Result_RESULT_OK, "");
      break;
    case apprentice_link_Envelope_estop_tag:
      estop_ = true;
      faults_ |= 1u << apprentice_link_FaultCode_FAULT_ESTOP;
      if (motion_ != apprentice_link_MotionState_MOTION_IDLE) motion_result_ = apprentice_link_Result_RESULT_STOPPED;
      motion_ = apprentice_link_MotionState_MOTION_ESTOP;
      q_ref_ = q_;  // hold exactly where it is
      qd_ref_.setZero();
      servo_.reset();
      gripper_.hold();
      ack(seq, apprentice_link_Result_RESULT_OK, "e-stop latched");
      break;
    case apprentice_link_Envelope_reset_tag:
      if (motion_ == apprentice_link_MotionState_MOTION_STOPPING) {
        ack(seq, apprentice_link_Result_RESULT_REJECTED, "still stopping");
        break;
      }
      estop_ = false;
      faults_ = 0;
      for (auto& s : saturated_ticks_) s = 0;
      motion_ = apprentice_link_MotionState_MOTION_IDLE;
      q_ref_ = q_;
      qd_ref_.setZero();
      servo_.reset();
      ack(seq, apprentice_link_Result_RESULT_OK, "faults cleared");
      break;
    case apprentice_link_Envelope_status_request_tag:
      sendStatus();
      break;
    case apprentice_link_Envelope_telemetry_config_tag: {
      const auto& c = env.body.telemetry_config;
      if (c.telemetry_hz > Scheduler::kTickRateHz ||
          (c.telemetry_hz != 0 && Scheduler::kTickRateHz % c.telemetry_hz != 0)) {
        ack(seq, apprentice_link_Result_RESULT_INVALID, "telemetry_hz must divide 1000");
        break;
      }
      sched_.setRate(telemetry_task_, c.telemetry_hz == 0 ? 0 : Scheduler::kTickRateHz / c.telemetry_hz);
      glove_stream_ = c.glove;
      ack(seq, apprentice_link_Result_RESULT_OK, "");
      break;
    }
    case apprentice_link_Envelope_set_param_tag: {
      const auto& s = env.body.set_param;
      Param p;
      if (!findParam(s.name, p)) {
        ack(seq, apprentice_link_Result_RESULT_INVALID, "unknown parameter");
        break;
      }
      if (!params_.set(p, s.value)) {
        ack(seq, apprentice_link_Result_RESULT_INVALID, "value out of range");
        break;
      }
      if (s.persist && params_.save(param_store_) != hal::Status::kOk) {
        ack(seq, apprentice_link_Result_RESULT_STORAGE_ERROR, "parameter store write failed");
        break;
      }
      ack(seq, apprentice_link_Result_RESULT_OK, "");
      break;
    }
    case apprentice_link_Envelope_get_param_tag: {
      tx_ = apprentice_link_Envelope_init_zero;
      tx_.which_body = apprentice_link_Envelope_param_value_tag;
      auto& v = tx_.body.param_value;
      copyText(v.name, sizeof(v.name), env.body.get_param.name);
      Param p;
      v.found = findParam(env.body.get_param.name, p);
      v.value = v.found ? params_.get(p) : 0.0f;
      link_.send(tx_);
      break;
    }
    case apprentice_link_Envelope_model_chunk_tag:
      onModelChunk(seq, env.body.model_chunk);
      break;
    case apprentice_link_Envelope_teleop_tag:
      onTeleop(seq, env.body.teleop);
      break;
    default:
      // A body this firmware receives but never serves (one the firmware itself sends).
      link_.countUnknownBody();
      ack(seq, apprentice_link_Result_RESULT_NOT_SUPPORTED, "not a command");
      break;
  }
}

// ---- motions ----------------------------------------------------------------------------

void Firmware::startJointMove(uint32_t seq, const apprentice_link_JointMove& m) {
  if (!acceptingMotion(seq)) return;
  if (m.position_rad_count != kJoints) {
    ack(seq, apprentice_link_Result_RESULT_INVALID, "joint move needs 6 positions");
    return;
  }
  Vector6d target;
  for (int i = 0; i < kJoints; ++i) {
    if (!finite(m.position_rad[i])) {
      ack(seq, apprentice_link_Result_RESULT_INVALID, "joint target is not finite");
      return;
    }
    target[i] = m.position_rad[i];
    if (target[i] < q_min_[i] + kJointLimitMargin_rad || target[i] > q_max_[i] - kJointLimitMargin_rad) {
      ack(seq, apprentice_link_Result_RESULT_INVALID, "joint target outside limits");
      return;
    }
  }
  const double vs = m.max_velocity_scale == 0.0f ? params_.get(Param::kJointVelScale) : m.max_velocity_scale;
  const double as = m.max_acceleration_scale == 0.0f ? 0.5 : m.max_acceleration_scale;
  if (!(vs > 0.0 && vs <= 1.0) || !(as > 0.0 && as <= 1.0)) {
    ack(seq, apprentice_link_Result_RESULT_INVALID, "scales must be in (0, 1]");
    return;
  }
  // Check the end pose is inside the workspace (the path is checked while moving).
  Kinematics k;
  forwardKinematics(model_, target, k);
  if (!insideWorkspace(k.tool.translation(), 0.0)) {
    ack(seq, apprentice_link_Result_RESULT_UNREACHABLE, "joint target puts the tool outside the workspace");
    return;
  }
  motion_seq_ = seq;
  if (!joint_traj_.plan(q_ref_, target, v_max_ * vs, a_max_ * as)) {
    motion_result_ = apprentice_link_Result_RESULT_OK;
    motion_ = apprentice_link_MotionState_MOTION_IDLE;
    ack(seq, apprentice_link_Result_RESULT_OK, "already there");
    return;
  }
  motion_t0_s_ = now_s();
  motion_ = apprentice_link_MotionState_MOTION_JOINT_MOVE;
  ack(seq, apprentice_link_Result_RESULT_OK, "");
}

void Firmware::startCartesianMove(uint32_t seq, const apprentice_link_CartesianMove& m) {
  if (!acceptingMotion(seq)) return;
  const auto& t = m.target;
  const float vals[] = {t.x_m, t.y_m, t.z_m, t.qw, t.qx, t.qy, t.qz, m.max_velocity_m_s,
                        m.max_acceleration_m_s2};
  for (float v : vals) {
    if (!finite(v)) {
      ack(seq, apprentice_link_Result_RESULT_INVALID, "pose is not finite");
      return;
    }
  }
  Eigen::Quaterniond qt(t.qw, t.qx, t.qy, t.qz);
  if (fabs(qt.norm() - 1.0) > 0.01) {
    ack(seq, apprentice_link_Result_RESULT_INVALID, "quaternion is not unit length");
    return;
  }
  qt.normalize();
  const double v = m.max_velocity_m_s == 0.0f ? params_.get(Param::kCartVel_m_s) : m.max_velocity_m_s;
  const double a = m.max_acceleration_m_s2 == 0.0f ? params_.get(Param::kCartAcc_m_s2) : m.max_acceleration_m_s2;
  if (!(v > 0.0 && v <= 1.0) || !(a > 0.0 && a <= 3.0)) {
    ack(seq, apprentice_link_Result_RESULT_INVALID, "speed must be in (0, 1] m/s, acceleration in (0, 3]");
    return;
  }
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = qt.toRotationMatrix();
  target.translation() = Eigen::Vector3d(t.x_m, t.y_m, t.z_m);
  if (!insideWorkspace(target.translation(), 0.0)) {
    ack(seq, apprentice_link_Result_RESULT_UNREACHABLE, "target outside the workspace");
    return;
  }
  // Start from where the reference is now, not from the sensed pose, so a move chains
  // smoothly from a hold.
  Kinematics k;
  forwardKinematics(model_, q_ref_, k);
  CartesianTrajectory plan;
  if (!plan.plan(k.tool, target, v, a, 1.0, 2.0)) {
    motion_seq_ = seq;
    motion_result_ = apprentice_link_Result_RESULT_OK;
    ack(seq, apprentice_link_Result_RESULT_OK, "already there");
    return;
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
    IkResult r = solveIk(model_, pose, q_min_, q_max_, q);
    if (!r.converged || r.position_error_m > 1e-4 || (q - before).cwiseAbs().maxCoeff() > 0.6) {
      ack(seq, apprentice_link_Result_RESULT_UNREACHABLE, "no joint solution along the line");
      return;
    }
  }
  cart_traj_ = plan;
  motion_seq_ = seq;
  motion_t0_s_ = now_s();
  motion_ = apprentice_link_MotionState_MOTION_CARTESIAN_MOVE;
  ack(seq, apprentice_link_Result_RESULT_OK, "");
}

void Firmware::controlledStop(apprentice_link_Result result) {
  const double t = now_s() - motion_t0_s_;
  if (motion_ == apprentice_link_MotionState_MOTION_JOINT_MOVE) joint_traj_.profile().brake(t);
  else if (motion_ == apprentice_link_MotionState_MOTION_CARTESIAN_MOVE) cart_traj_.profile().brake(t);
  else return;
  stopping_from_ = motion_;
  stop_result_ = result;
  motion_ = apprentice_link_MotionState_MOTION_STOPPING;
}

void Firmware::updateMotion() {
  if (motion_ == apprentice_link_MotionState_MOTION_TELEOP) {
    teleopStep();
    return;
  }
  apprentice_link_MotionState kind = motion_ == apprentice_link_MotionState_MOTION_STOPPING ? stopping_from_ : motion_;
  if (kind != apprentice_link_MotionState_MOTION_JOINT_MOVE && kind != apprentice_link_MotionState_MOTION_CARTESIAN_MOVE) {
    qd_ref_.setZero();
    return;
  }
  const double t = now_s() - motion_t0_s_;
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
    const IkResult r = solveIk(model_, pose, q_min_, q_max_, q, opt);
    if (r.position_error_m > 0.002 || r.orientation_error_rad > 0.02) {
      raise(apprentice_link_FaultCode_FAULT_TRACKING, 0, r.position_error_m, "IK lost the line");
      qd_ref_.setZero();
      motion_ = apprentice_link_MotionState_MOTION_IDLE;
      motion_result_ = apprentice_link_Result_RESULT_STOPPED;
      return;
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
}

bool Firmware::insideWorkspace(const Eigen::Vector3d& p, double margin) const {
  return p.x() >= params_.get(Param::kWorkspaceXMin_m) - margin &&
         p.x() <= params_.get(Param::kWorkspaceXMax_m) + margin &&
         p.y() >= params_.get(Param::kWorkspaceYMin_m) - margin &&
         p.y() <= params_.get(Param::kWorkspaceYMax_m) + margin &&
         p.z() >= params_.get(Param::kWorkspaceZMin_m) - margin &&
         p.z() <= params_.get(Param::kWorkspaceZMax_m) + margin;
}

void Firmware::checkSafety() {
  if (!sensed_ok_) return;
  for (int i = 0; i < kJoints; ++i) {
    if (q_[i] < q_min_[i] || q_[i] > q_max_[i])
      raise(apprentice_link_FaultCode_FAULT_JOINT_LIMIT, i, q_[i], "joint beyond its limit");
    if (fabs(qd_[i]) > kVelocityFaultFactor * v_max_[i])
      raise(apprentice_link_FaultCode_FAULT_VELOCITY_LIMIT, i, qd_[i], "joint too fast");
  }
  if (!insideWorkspace(tool_.translation(), 0.01))
    raise(apprentice_link_FaultCode_FAULT_WORKSPACE_LIMIT, 0, tool_.translation().z(),
          "tool left the workspace");
  // Watchdog: a silent link while moving stops the motion (firmware time).
  const bool moving = motion_ == apprentice_link_MotionState_MOTION_JOINT_MOVE ||
                      motion_ == apprentice_link_MotionState_MOTION_CARTESIAN_MOVE ||
                      motion_ == apprentice_link_MotionState_MOTION_TELEOP;
  const uint64_t silence_us = hal_.clock.micros() - last_rx_us_;
  if (moving && silence_us > static_cast<uint64_t>(params_.get(Param::kWatchdog_ms) * 1000.0f))
    raise(apprentice_link_FaultCode_FAULT_WATCHDOG, 0, silence_us * 1e-3, "link silent while moving");
}

void Firmware::taskControl(void* p) {
  auto& f = *static_cast<Firmware*>(p);
  if (!f.sensed_ok_) {
    const double zero[kJoints] = {0, 0, 0, 0, 0, 0};
    f.hal_.arm.writeTorques(zero);
    return;
  }
  f.updateMotion();
  f.checkSafety();
  const Vector6d g = gravityTorques(f.model_, f.q_);
  f.tau_ = f.servo_.update(f.q_, f.qd_, f.q_ref_, f.qd_ref_, g, kDt_s,
                           f.params_.get(Param::kServoKpScale), f.params_.get(Param::kServoKdScale));
  const unsigned sat = f.servo_.saturated();
  for (int i = 0; i < kJoints; ++i) {
    f.saturated_ticks_[i] = (sat >> i) & 1u ? f.saturated_ticks_[i] + 1 : 0;
    if (f.saturated_ticks_[i] > kSaturationFaultTicks)
      f.raise(apprentice_link_FaultCode_FAULT_TORQUE_LIMIT, i, f.tau_[i], "torque saturated");
  }
  double tau[kJoints];
  for (int i = 0; i < kJoints; ++i) tau[i] = f.tau_[i];
  if (f.hal_.arm.writeTorques(tau) != hal::Status::kOk)
    f.raise(apprentice_link_FaultCode_FAULT_HAL, 0, 0.0, "torque write failed");
  f.hal_.gripper.writeForce(f.gripper_.update(f.grip_, kDt_s));
  if (f.faults_ != 0 && f.motion_ == apprentice_link_MotionState_MOTION_IDLE && !f.estop_)
    f.motion_ = apprentice_link_MotionState_MOTION_FAULT;
}

// ---- gripper ----------------------------------------------------------------------------

void Firmware::onGripper(uint32_t seq, const apprentice_link_GripperCommand& g) {
  if (estop_ || faults_ != 0) {
    ack(seq, apprentice_link_Result_RESULT_REJECTED, "fault or e-stop latched: send Reset");
    return;
  }
  if (!finite(g.width_m) || !finite(g.force_n) || g.force_n < 0.0f) {
    ack(seq, apprentice_link_Result_RESULT_INVALID, "width and force must be finite, force >= 0");
    return;
  }
  const double force = g.force_n == 0.0f ? params_.get(Param::kGripForce_n) : g.force_n;
  switch (g.mode) {
    case apprentice_link_GripperCommand_Mode_MODE_OPEN:
      gripper_.open();
      break;
    case apprentice_link_GripperCommand_Mode_MODE_CLOSE:
      gripper_.close(force);
      break;
    case apprentice_link_GripperCommand_Mode_MODE_POSITION:
      if (g.width_m < 0.0f || g.width_m > 0.2f) {
        ack(seq, apprentice_link_Result_RESULT_INVALID, "width out of range");
        return;
      }
      gripper_.position(g.width_m, force);
      break;
    default:
      ack(seq, apprentice_link_Result_RESULT_INVALID, "unknown gripper mode");
      return;
  }
  gripper_seq_ = seq;
  ack(seq, apprentice_link_Result_RESULT_OK, "");
}

// ---- glove and telemetry ----------------------------------------------------------------

void Firmware::taskGlove(void* p) {
  auto& f = *static_cast<Firmware*>(p);
  hal::GloveReading g;
  if (f.hal_.glove.read(g) != hal::Status::kOk) return;
  if (f.motion_ == apprentice_link_MotionState_MOTION_TELEOP) f.teleopGlove(g);
  if (!f.handshaken_ || !f.glove_stream_) return;
  f.tx_ = apprentice_link_Envelope_init_zero;
  f.tx_.which_body = apprentice_link_Envelope_glove_tag;
  toGloveSample(g, f.tx_.body.glove);
  f.link_.send(f.tx_);
}

void Firmware::taskTelemetry(void* p) { static_cast<Firmware*>(p)->sendTelemetry(); }

void Firmware::sendTelemetry() {
  if (!handshaken_) return;
  tx_ = apprentice_link_Envelope_init_zero;
  tx_.which_body = apprentice_link_Envelope_telemetry_tag;
  auto& t = tx_.body.telemetry;
  t.time_us = hal_.clock.micros();
  t.position_rad_count = t.velocity_rad_s_count = t.torque_nm_count = kJoints;
  for (int i = 0; i < kJoints; ++i) {
    t.position_rad[i] = static_cast<float>(q_[i]);
    t.velocity_rad_s[i] = static_cast<float>(qd_[i]);
    t.torque_nm[i] = static_cast<float>(tau_[i]);
  }
  t.has_tool = true;
  toPose(tool_, t.tool);
  t.has_gripper = true;
  t.gripper.width_m = static_cast<float>(grip_.width_m);
  t.gripper.force_n = static_cast<float>(grip_.force_n);
  t.gripper.contact = gripper_.contact();
  t.gripper.moving = gripper_.moving();
  t.motion = motion_;
  t.faults = faults_;
  t.motion_seq = motion_seq_;
  t.motion_result = motion_result_;
  t.gripper_seq = gripper_seq_;
  t.state_probability_count = static_cast<pb_size_t>(fixture_.states());
  for (int i = 0; i < fixture_.states(); ++i) t.state_probability[i] = fixture_.probabilities()[i];
  t.fixturing_factor = fixture_.fixturingFactor();
  t.fixture_state = static_cast<uint32_t>(fixture_.state());
  link_.send(tx_);
}

void Firmware::sendStatus() {
  tx_ = apprentice_link_Envelope_init_zero;
  tx_.which_body = apprentice_link_Envelope_status_tag;
  auto& s = tx_.body.status;
  s.time_us = hal_.clock.micros();
  s.motion = motion_;
  s.faults = faults_;
  s.handshaken = handshaken_;
  s.has_link = true;
  s.link = link_.counters();
  s.param_generation = param_store_.find() >= 0 ? param_store_.generation() : 0;
  s.control_overruns = sched_.overruns();
  s.ticks = sched_.ticks();
  link_.send(tx_);
}

}  // namespace apprentice::fw
