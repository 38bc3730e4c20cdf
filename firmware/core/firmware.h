// The firmware: everything that runs on the arm's controller board, driven by a 1 kHz tick.
// All storage is inside this object (place it in static memory); it never allocates, never
// throws, and reports trouble as status codes and Fault messages on the link.
#pragma once
#include <stdint.h>

#include "firmware/core/arm_model.h"
#include "firmware/core/dual_slot_store.h"
#include "firmware/core/gripper_control.h"
#include "firmware/core/hand_tracker.h"
#include "firmware/core/ik.h"
#include "firmware/core/params.h"
#include "firmware/core/scheduler.h"
#include "firmware/core/servo.h"
#include "firmware/core/trajectory.h"
#include "firmware/core/virtual_fixture.h"
#include "firmware/link/endpoint.h"
#include "hal/hal.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

/// Layout of the non-volatile store (bytes). The simulator's store is at least this big.
struct StoreLayout {
  static constexpr size_t kParamsOffset = 0;
  static constexpr size_t kParamsSlot = 4096;
  static constexpr size_t kModelOffset = 64 * 1024;
  static constexpr size_t kModelSlot = 64 * 1024;
  static constexpr size_t kMinimumSize = kModelOffset + 2 * kModelSlot;
};

/// What a ModelChunk upload carries (ModelChunk.kind).
enum class ModelKind : uint32_t {
  kFixture = 1,  ///< apprentice.fixture.FixtureModel (virtual fixtures, thesis ch. 2)
};

/// Build-time identity of this firmware; tests may change the schema hash to act as a
/// firmware built from another schema.
struct FirmwareConfig {
  uint32_t protocol_version;
  uint32_t schema_hash;
  uint32_t fixture_schema_hash;
};
FirmwareConfig defaultFirmwareConfig();

class Firmware {
 public:
  Firmware(const hal::Hal& hal, const FirmwareConfig& config);
  /// Reads limits and parameters, holds the arm where it is. Call once before tick().
  hal::Status init();
  /// One 1 kHz control tick: link, motion, safety, servo, gripper, glove, telemetry.
  void tick();
  /// The arm was moved under the firmware (a simulator reset, a manual move with brakes
  /// released): cancels any motion and holds the arm where the encoders say it is now.
  void holdCurrentPosition();

  // Read-only views for tests and the simulator's console.
  apprentice_link_MotionState motion() const { return motion_; }
  uint32_t faults() const { return faults_; }
  bool handshaken() const { return handshaken_; }
  const apprentice_link_LinkCounters& linkCounters() const { return link_.counters(); }
  const Vector6d& jointReference() const { return q_ref_; }
  const Vector6d& jointPosition() const { return q_; }
  const Vector6d& commandedTorque() const { return tau_; }
  const Eigen::Isometry3d& toolPose() const { return tool_; }
  uint64_t ticks() const { return sched_.ticks(); }
  const ParamTable& params() const { return params_; }
  const GripperControl& gripper() const { return gripper_; }
  uint32_t modelGeneration() { return model_store_.find() >= 0 ? model_store_.generation() : 0; }
  const ArmModel& model() const { return model_; }
  const VirtualFixture& fixture() const { return fixture_; }

 private:
  // Scheduler tasks.
  static void taskSense(void* self);
  static void taskLink(void* self);
  static void taskControl(void* self);
  static void taskGlove(void* self);
  static void taskTelemetry(void* self);

  void noticeNewPeer();
  void handle(const apprentice_link_Envelope& env);
  void ack(uint32_t seq, apprentice_link_Result r, const char* detail);
  void sendFault(apprentice_link_FaultCode code, int joint, double value, const char* detail);
  void raise(apprentice_link_FaultCode code, int joint, double value, const char* detail);
  bool acceptingMotion(uint32_t seq);
  void startJointMove(uint32_t seq, const apprentice_link_JointMove& m);
  void startCartesianMove(uint32_t seq, const apprentice_link_CartesianMove& m);
  void onGripper(uint32_t seq, const apprentice_link_GripperCommand& g);
  void onModelChunk(uint32_t seq, const apprentice_link_ModelChunk& c);
  void onTeleop(uint32_t seq, const apprentice_link_Teleop& t);
  void teleopGlove(const hal::GloveReading& g);
  /// The fixture's observation of the hand position h: a dead-zone step, or with
  /// fixture.per_sample the step so far (VirtualFixture::preview).
  void observeHand(const Eigen::Vector3d& h);
  void teleopStep();
  bool loadStoredFixture(bool pending);
  void controlledStop(apprentice_link_Result result);
  void updateMotion();
  void checkSafety();
  bool insideWorkspace(const Eigen::Vector3d& p, double margin_m) const;
  void sendTelemetry();
  void sendStatus();
  double now_s() const { return hal_.clock.micros() * 1e-6; }

  hal::Hal hal_;
  FirmwareConfig config_;
  ArmModel model_;
  LinkEndpoint link_;
  Scheduler sched_;
  int telemetry_task_ = -1;
  DualSlotStore param_store_, model_store_;
  ParamTable params_;
  JointServo servo_;
  GripperControl gripper_;
  hal::JointLimits limits_[kJoints]{};
  Vector6d q_min_, q_max_, v_max_, a_max_, tau_max_;

  // Sensed state.
  Vector6d q_ = Vector6d::Zero(), qd_ = Vector6d::Zero();
  Eigen::Isometry3d tool_ = Eigen::Isometry3d::Identity();
  hal::GripperReading grip_{};
  double grip_width_prev_m_ = 0.0, grip_speed_m_s_ = 0.0;
  bool grip_width_valid_ = false;
  bool sensed_ok_ = false;

  // Motion.
  apprentice_link_MotionState motion_ = apprentice_link_MotionState_MOTION_IDLE;
  apprentice_link_MotionState stopping_from_ = apprentice_link_MotionState_MOTION_IDLE;
  JointTrajectory joint_traj_;
  CartesianTrajectory cart_traj_;
  double motion_t0_s_ = 0.0;
  Vector6d q_ref_ = Vector6d::Zero(), qd_ref_ = Vector6d::Zero(), tau_ = Vector6d::Zero();
  uint32_t motion_seq_ = 0, gripper_seq_ = 0;
  apprentice_link_Result motion_result_ = apprentice_link_Result_RESULT_OK;
  apprentice_link_Result stop_result_ = apprentice_link_Result_RESULT_STOPPED;

  // Safety.
  uint32_t faults_ = 0;
  bool estop_ = false;
  uint32_t saturated_ticks_[kJoints]{};

  // Link.
  bool handshaken_ = false;
  uint32_t connections_seen_ = 0;
  uint64_t last_rx_us_ = 0;
  bool glove_stream_ = false;
  apprentice_link_Envelope rx_{}, tx_{};

  // Teleoperation and the virtual fixture.
  VirtualFixture fixture_;
  bool teleop_fixture_ = false;
  double teleop_scale_ = 1.0, teleop_max_speed_ = 0.3;
  Eigen::Isometry3d teleop_ref_ = Eigen::Isometry3d::Identity();
  HandTracker hand_tracker_;
  Eigen::Vector3d hand_stored_m_ = Eigen::Vector3d::Zero();
  uint64_t hand_prev_us_ = 0;
  bool hand_valid_ = false;
  Eigen::Vector3d v_user_ = Eigen::Vector3d::Zero();
  uint64_t v_user_us_ = 0;

  // Model upload in progress.
  bool uploading_ = false;
  uint32_t upload_kind_ = 0, upload_total_ = 0, upload_next_ = 0, upload_crc_ = 0;
  uint32_t upload_running_crc_ = 0, upload_payload_crc_ = 0;
};

}  // namespace apprentice::fw
