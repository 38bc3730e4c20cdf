// The firmware: everything that runs on the arm's controller board, driven by a 1 kHz tick.
// It is made of parts, each with its own state: the link session, the arm's sensing, safety,
// motion supervision, the parallel-jaw gripper, teleoperation with the virtual fixture and
// model upload; this class owns them, runs them from the scheduler and dispatches the host's
// commands to them. Devices the board does not have (hal::Devices) answer "not supported".
// All storage is inside this object (place it in static memory); it never allocates, never
// throws, and reports trouble as status codes and Fault messages on the link.
#pragma once
#include <stdint.h>

#include "firmware/core/arm_io.h"
#include "firmware/core/arm_model.h"
#include "firmware/core/command_result.h"
#include "firmware/core/dual_slot_store.h"
#include "firmware/core/jaw_gripper.h"
#include "firmware/core/link_session.h"
#include "firmware/core/model_upload.h"
#include "firmware/core/motion_supervisor.h"
#include "firmware/core/params.h"
#include "firmware/core/safety.h"
#include "firmware/core/scheduler.h"
#include "firmware/core/teleoperation.h"
#include "firmware/core/virtual_fixture.h"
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

class Firmware final : private FaultReporter {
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
  apprentice_link_MotionState motion() const { return motion_.state(); }
  uint32_t faults() const { return safety_.faults(); }
  bool handshaken() const { return session_.handshaken(); }
  const apprentice_link_LinkCounters& linkCounters() const { return session_.counters(); }
  const Vector6d& jointReference() const { return motion_.qRef(); }
  const Vector6d& jointPosition() const { return arm_.q(); }
  const Vector6d& commandedTorque() const { return motion_.tau(); }
  const Eigen::Isometry3d& toolPose() const { return arm_.tool(); }
  uint64_t ticks() const { return sched_.ticks(); }
  const ParamTable& params() const { return params_; }
  const GripperControl& gripper() const { return gripper_.control(); }
  uint32_t modelGeneration() { return upload_.generation(); }
  const ArmModel& model() const { return model_; }
  const VirtualFixture& fixture() const { return fixture_; }

 private:
  // Scheduler tasks.
  static void taskSense(void* self);
  static void taskLink(void* self);
  static void taskControl(void* self);
  static void taskGlove(void* self);
  static void taskTelemetry(void* self);

  /// Latches the fault, reports it once and stops the motion.
  void raise(apprentice_link_FaultCode code, int joint, double value, const char* detail) override;
  void sense();
  void onNewPeer();
  void handle(const apprentice_link_Envelope& env);
  /// Why a command that moves the arm must wait, or nullptr.
  const char* motionRefusal() const;
  void onStop(uint32_t seq);
  void onEStop(uint32_t seq);
  void onReset(uint32_t seq);
  void onTelemetryConfig(uint32_t seq, const apprentice_link_TelemetryConfig& c);
  void onSetParam(uint32_t seq, const apprentice_link_SetParam& s);
  void onGetParam(const apprentice_link_GetParam& g);
  void onTeleop(uint32_t seq, const apprentice_link_Teleop& t);
  void answer(uint32_t seq, const CommandResult& r) { session_.ack(seq, r.result, r.detail); }
  void sendGlove(const hal::GloveReading& g);
  void sendTelemetry();
  void sendStatus();
  double now_s() const { return hal_.clock.micros() * 1e-6; }

  hal::Hal hal_;
  FirmwareConfig config_;
  ArmModel model_;
  LinkSession session_;
  Scheduler sched_;
  int telemetry_task_ = -1;
  bool glove_stream_ = false;
  DualSlotStore param_store_;
  ParamTable params_;
  ArmIo arm_;
  Safety safety_;
  MotionSupervisor motion_;
  JawGripper gripper_;
  VirtualFixture fixture_;
  Teleoperation teleop_;
  ModelUpload upload_;
  apprentice_link_Envelope rx_{};
};

}  // namespace apprentice::fw
