#include "firmware/core/firmware.h"

#include "firmware/core/glove_sample.h"

namespace apprentice::fw {

namespace {
constexpr uint32_t kParamMagic = 0x50524D31;  // "PRM1"
constexpr double kDt_s = 1.0 / Scheduler::kTickRateHz;
constexpr int kMaxEnvelopesPerTick = 16;

uint32_t deviceBits(const hal::Devices& d) {
  return (d.arm ? 1u << apprentice_link_Device_DEVICE_ARM : 0u) |
         (d.gripper ? 1u << apprentice_link_Device_DEVICE_GRIPPER : 0u) |
         (d.glove ? 1u << apprentice_link_Device_DEVICE_GLOVE : 0u);
}

void toPose(const Eigen::Isometry3d& T, apprentice_link_Pose& p) {
  const Eigen::Quaterniond q(T.linear());
  p = {T.translation().x(), T.translation().y(), T.translation().z(), q.w(), q.x(), q.y(), q.z()};
}
}  // namespace

Firmware::Firmware(const hal::Hal& hal, const FirmwareConfig& config)
    : hal_(hal),
      config_(config),
      model_(ArmModel::ur5()),
      session_(hal.link, hal.clock, config, hal.board, deviceBits(hal.devices), hal.random),
      sched_(hal.clock),
      param_store_(hal.store, StoreLayout::kParamsOffset, StoreLayout::kParamsSlot, kParamMagic),
      arm_(model_),
      motion_(model_, arm_, params_),
      teleop_(model_, arm_, params_, fixture_),
      upload_(hal.store, StoreLayout::kModelOffset, StoreLayout::kModelSlot, fixture_, config.fixture_schema_hash) {}

hal::Status Firmware::init() {
  if (arm_.init(hal_.devices.arm) != hal::Status::kOk) return hal::Status::kError;
  gripper_.init(hal_.devices.gripper);
  params_.load(param_store_);
  upload_.loadStored();  // a model uploaded before power-up, if any
  motion_.init();

  sched_.add("sense", &Firmware::taskSense, this, 1);
  sched_.add("link", &Firmware::taskLink, this, 1);
  sched_.add("control", &Firmware::taskControl, this, 1);
  sched_.add("glove", &Firmware::taskGlove, this, 1);
  telemetry_task_ = sched_.taskCount();
  sched_.add("telemetry", &Firmware::taskTelemetry, this, 0);
  session_.start();
  return hal::Status::kOk;
}

void Firmware::tick() { sched_.tick(); }

void Firmware::holdCurrentPosition() {
  sense();
  motion_.holdSensed();
  gripper_.open();
}

void Firmware::raise(apprentice_link_FaultCode code, int joint, double value, const char* detail) {
  if (!safety_.latch(code)) return;  // latched already: report once
  session_.sendFault(code, joint, value, detail);
  motion_.onFault(now_s());
}

// ---- sensing ----------------------------------------------------------------------------

void Firmware::taskSense(void* p) { static_cast<Firmware*>(p)->sense(); }

void Firmware::sense() {
  if (arm_.present() && !arm_.sense()) {
    raise(apprentice_link_FaultCode_FAULT_HAL, 0, 0.0, "arm encoder read failed");
    return;
  }
  if (gripper_.present() && !gripper_.sense(kDt_s)) raise(apprentice_link_FaultCode_FAULT_HAL, 0, 0.0, "gripper read failed");
}

// ---- control ----------------------------------------------------------------------------

void Firmware::taskControl(void* p) {
  auto& f = *static_cast<Firmware*>(p);
  if (f.arm_.present()) {
    if (!f.arm_.sensed()) {
      f.arm_.writeTorques(Vector6d::Zero());
      return;
    }
    if (f.motion_.state() == apprentice_link_MotionState_MOTION_TELEOP) {
      Vector6d q, qd;
      f.teleop_.step(f.hal_.clock.micros(), f.motion_.qRef(), q, qd);
      f.motion_.setReference(q, qd);
    } else {
      double error_m = 0.0;
      if (!f.motion_.update(f.now_s(), error_m))
        f.raise(apprentice_link_FaultCode_FAULT_TRACKING, 0, error_m, "IK lost the line");
    }
    f.safety_.check(f.arm_, f.params_, f.motion_.moving(), f.session_.silence_us(), f);
    const Vector6d& tau = f.motion_.servo(kDt_s);
    f.safety_.countSaturation(f.motion_.saturated(), tau, f);
    if (f.arm_.writeTorques(tau) != hal::Status::kOk)
      f.raise(apprentice_link_FaultCode_FAULT_HAL, 0, 0.0, "torque write failed");
  }
  f.gripper_.update(kDt_s);
  if (f.safety_.faults() != 0 && f.motion_.state() == apprentice_link_MotionState_MOTION_IDLE &&
      !f.safety_.estopped())
    f.motion_.enterFault();
}

// ---- link -------------------------------------------------------------------------------

void Firmware::taskLink(void* p) {
  auto& f = *static_cast<Firmware*>(p);
  for (int n = 0; n < kMaxEnvelopesPerTick && f.session_.receive(f.rx_); ++n) {
    f.onNewPeer();
    f.handle(f.rx_);
  }
  f.onNewPeer();
}

void Firmware::onNewPeer() {
  if (!session_.newPeer()) return;
  sched_.setRate(telemetry_task_, 0);
  glove_stream_ = false;
}

const char* Firmware::motionRefusal() const {
  if (const char* why = safety_.refusal()) return why;
  if (motion_.stopping()) return "still stopping";
  return nullptr;
}

void Firmware::handle(const apprentice_link_Envelope& env) {
  // A command is known by its first try's seq: a retry (or a late duplicate of the first try)
  // of one that was answered is answered again, not run again.
  const uint32_t seq = env.retry_of != 0 ? env.retry_of : env.seq;
  if (session_.ackAgain(seq)) return;
  if (env.which_body == apprentice_link_Envelope_hello_tag) {
    if (session_.answerHello(env.body.hello)) {
      const uint32_t hz = static_cast<uint32_t>(params_.get(Param::kTelemetryHz));
      sched_.setRate(telemetry_task_, hz == 0 ? 0 : Scheduler::kTickRateHz / hz);
    }
    return;
  }
  if (env.which_body == apprentice_link_Envelope_heartbeat_tag) return;
  if (!session_.handshaken()) {
    session_.countNotHandshaken();
    session_.ack(seq, apprentice_link_Result_RESULT_NOT_HANDSHAKEN, "say Hello first");
    return;
  }
  const bool arm_command = env.which_body == apprentice_link_Envelope_joint_move_tag ||
                           env.which_body == apprentice_link_Envelope_cartesian_move_tag;
  if (arm_command && !arm_.present()) {
    session_.ack(seq, apprentice_link_Result_RESULT_NOT_SUPPORTED, "this board has no arm");
    return;
  }
  if (arm_command) {
    if (const char* why = motionRefusal()) {
      session_.ack(seq, apprentice_link_Result_RESULT_REJECTED, why);
      return;
    }
  }
  switch (env.which_body) {
    case apprentice_link_Envelope_joint_move_tag:
      answer(seq, motion_.startJointMove(seq, env.body.joint_move, now_s()));
      break;
    case apprentice_link_Envelope_cartesian_move_tag:
      answer(seq, motion_.startCartesianMove(seq, env.body.cartesian_move, now_s()));
      break;
    case apprentice_link_Envelope_gripper_tag:
      if (safety_.refusal())
        session_.ack(seq, apprentice_link_Result_RESULT_REJECTED, "fault or e-stop latched: send Reset");
      else
        answer(seq, gripper_.command(seq, env.body.gripper, params_));
      break;
    case apprentice_link_Envelope_stop_tag:
      onStop(seq);
      break;
    case apprentice_link_Envelope_estop_tag:
      onEStop(seq);
      break;
    case apprentice_link_Envelope_reset_tag:
      onReset(seq);
      break;
    case apprentice_link_Envelope_status_request_tag:
      sendStatus();
      break;
    case apprentice_link_Envelope_telemetry_config_tag:
      onTelemetryConfig(seq, env.body.telemetry_config);
      break;
    case apprentice_link_Envelope_set_param_tag:
      onSetParam(seq, env.body.set_param);
      break;
    case apprentice_link_Envelope_get_param_tag:
      onGetParam(env.body.get_param);
      break;
    case apprentice_link_Envelope_model_chunk_tag:
      answer(seq, upload_.onChunk(env.body.model_chunk));
      break;
    case apprentice_link_Envelope_teleop_tag:
      onTeleop(seq, env.body.teleop);
      break;
    default:
      // A body this firmware receives but never serves (one the firmware itself sends).
      session_.countUnknownBody();
      session_.ack(seq, apprentice_link_Result_RESULT_NOT_SUPPORTED, "not a command");
      break;
  }
}

void Firmware::onStop(uint32_t seq) {
  motion_.stop(now_s());
  session_.ack(seq, apprentice_link_Result_RESULT_OK, "");
}

void Firmware::onEStop(uint32_t seq) {
  safety_.estop();
  motion_.estop();
  gripper_.hold();
  session_.ack(seq, apprentice_link_Result_RESULT_OK, "e-stop latched");
}

void Firmware::onReset(uint32_t seq) {
  if (!motion_.reset()) {
    session_.ack(seq, apprentice_link_Result_RESULT_REJECTED, "still stopping");
    return;
  }
  safety_.reset();
  session_.ack(seq, apprentice_link_Result_RESULT_OK, "faults cleared");
}

void Firmware::onTelemetryConfig(uint32_t seq, const apprentice_link_TelemetryConfig& c) {
  if (c.telemetry_hz > Scheduler::kTickRateHz ||
      (c.telemetry_hz != 0 && Scheduler::kTickRateHz % c.telemetry_hz != 0)) {
    session_.ack(seq, apprentice_link_Result_RESULT_INVALID, "telemetry_hz must divide 1000");
    return;
  }
  if (c.glove && !hal_.devices.glove) {
    session_.ack(seq, apprentice_link_Result_RESULT_NOT_SUPPORTED, "this board has no glove");
    return;
  }
  sched_.setRate(telemetry_task_, c.telemetry_hz == 0 ? 0 : Scheduler::kTickRateHz / c.telemetry_hz);
  glove_stream_ = c.glove;
  session_.ack(seq, apprentice_link_Result_RESULT_OK, "");
}

void Firmware::onSetParam(uint32_t seq, const apprentice_link_SetParam& s) {
  Param p;
  if (!findParam(s.name, p)) {
    session_.ack(seq, apprentice_link_Result_RESULT_INVALID, "unknown parameter");
    return;
  }
  if (!params_.set(p, s.value)) {
    session_.ack(seq, apprentice_link_Result_RESULT_INVALID, "value out of range");
    return;
  }
  if (s.persist && params_.save(param_store_) != hal::Status::kOk) {
    session_.ack(seq, apprentice_link_Result_RESULT_STORAGE_ERROR, "parameter store write failed");
    return;
  }
  session_.ack(seq, apprentice_link_Result_RESULT_OK, "");
}

void Firmware::onGetParam(const apprentice_link_GetParam& g) {
  auto& v = session_.message(apprentice_link_Envelope_param_value_tag).body.param_value;
  copyText(v.name, sizeof(v.name), g.name);
  Param p;
  v.found = findParam(g.name, p);
  v.value = v.found ? params_.get(p) : 0.0f;
  session_.send();
}

void Firmware::onTeleop(uint32_t seq, const apprentice_link_Teleop& t) {
  if (!t.enable) {
    motion_.endTeleop(apprentice_link_Result_RESULT_OK);
    session_.ack(seq, apprentice_link_Result_RESULT_OK, "");
    return;
  }
  if (!arm_.present() || !hal_.devices.glove) {
    session_.ack(seq, apprentice_link_Result_RESULT_NOT_SUPPORTED, "teleoperation needs an arm and a glove");
    return;
  }
  if (const char* why = motionRefusal()) {
    session_.ack(seq, apprentice_link_Result_RESULT_REJECTED, why);
    return;
  }
  if (motion_.state() != apprentice_link_MotionState_MOTION_IDLE) {
    session_.ack(seq, apprentice_link_Result_RESULT_REJECTED, "a motion is running: Stop it first");
    return;
  }
  const CommandResult r = teleop_.start(t, motion_.qRef());
  if (r.result == apprentice_link_Result_RESULT_OK) motion_.startTeleop(seq);
  answer(seq, r);
}

// ---- glove and telemetry ----------------------------------------------------------------

void Firmware::taskGlove(void* p) {
  auto& f = *static_cast<Firmware*>(p);
  hal::GloveReading g;
  if (!f.hal_.devices.glove || f.hal_.devices.glove->read(g) != hal::Status::kOk) return;
  f.teleop_.onGlove(g, f.motion_.state() == apprentice_link_MotionState_MOTION_TELEOP);
  if (f.session_.handshaken() && f.glove_stream_) f.sendGlove(g);
}

void Firmware::sendGlove(const hal::GloveReading& g) {
  toGloveSample(g, session_.message(apprentice_link_Envelope_glove_tag).body.glove);
  session_.send();
}

void Firmware::taskTelemetry(void* p) { static_cast<Firmware*>(p)->sendTelemetry(); }

void Firmware::sendTelemetry() {
  if (!session_.handshaken()) return;
  auto& t = session_.message(apprentice_link_Envelope_telemetry_tag).body.telemetry;
  t.time_us = hal_.clock.micros();
  if (arm_.present()) {
    t.position_rad_count = t.velocity_rad_s_count = t.torque_nm_count = kJoints;
    for (int i = 0; i < kJoints; ++i) {
      t.position_rad[i] = static_cast<float>(arm_.q()[i]);
      t.velocity_rad_s[i] = static_cast<float>(arm_.qd()[i]);
      t.torque_nm[i] = static_cast<float>(motion_.tau()[i]);
    }
    t.has_tool = true;
    toPose(arm_.tool(), t.tool);
  }
  if (gripper_.present()) {
    t.has_gripper = true;
    t.gripper.width_m = static_cast<float>(gripper_.reading().width_m);
    t.gripper.force_n = static_cast<float>(gripper_.reading().force_n);
    t.gripper.contact = gripper_.control().contact();
    t.gripper.moving = gripper_.control().moving();
  }
  t.motion = motion_.state();
  t.faults = safety_.faults();
  t.motion_seq = motion_.seq();
  t.motion_result = motion_.result();
  t.gripper_seq = gripper_.seq();
  t.state_probability_count = static_cast<pb_size_t>(fixture_.states());
  for (int i = 0; i < fixture_.states(); ++i) t.state_probability[i] = fixture_.probabilities()[i];
  t.fixturing_factor = fixture_.fixturingFactor();
  t.fixture_state = static_cast<uint32_t>(fixture_.state());
  session_.send();
}

void Firmware::sendStatus() {
  auto& s = session_.message(apprentice_link_Envelope_status_tag).body.status;
  s.time_us = hal_.clock.micros();
  s.motion = motion_.state();
  s.faults = safety_.faults();
  s.handshaken = session_.handshaken();
  s.has_link = true;
  s.link = session_.counters();
  s.param_generation = param_store_.find() >= 0 ? param_store_.generation() : 0;
  s.control_overruns = sched_.overruns();
  s.ticks = sched_.ticks();
  session_.send();
}

}  // namespace apprentice::fw
