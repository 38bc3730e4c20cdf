// Safety supervision: the latched faults and e-stop, the checks of every control tick (joint
// limits, joint speeds, the tool's workspace, the link watchdog in firmware time) and the count
// of ticks a joint's torque stays saturated.
#pragma once
#include <stdint.h>

#include "firmware/core/arm_io.h"
#include "firmware/core/command_result.h"
#include "firmware/core/params.h"

namespace apprentice::fw {

class Safety {
 public:
  /// Latches code; true when it was not latched yet (then it is to be reported).
  bool latch(apprentice_link_FaultCode code);
  /// Bit set of the latched FaultCodes (Status.faults).
  uint32_t faults() const { return faults_; }
  bool estopped() const { return estop_; }
  /// Latches the e-stop (and its fault bit) until reset().
  void estop();
  /// Clears every fault, the e-stop and the saturation counts (the Reset command).
  void reset();
  /// Why a new command that moves something must wait, or nullptr when none is latched.
  const char* refusal() const;

  /// The checks of one control tick on the sensed arm; moving: a motion or teleoperation is
  /// running, so link silence longer than the watchdog parameter is a fault.
  void check(const ArmIo& arm, const ParamTable& params, bool moving, uint64_t link_silence_us,
             FaultReporter& report);
  /// Counts, per joint, the ticks its torque has been clipped (bit i of saturated_bits).
  void countSaturation(unsigned saturated_bits, const Vector6d& tau_nm, FaultReporter& report);

  /// A joint beyond this share of its speed limit is a fault.
  static constexpr double kVelocityFaultFactor = 1.25;
  /// Consecutive saturated ticks of one joint that make a torque fault (0.2 s at 1 kHz).
  static constexpr uint32_t kSaturationFaultTicks = 200;
  /// The tool may stray this far outside the workspace before it is a fault (m).
  static constexpr double kWorkspaceMargin_m = 0.01;

 private:
  uint32_t faults_ = 0;
  bool estop_ = false;
  uint32_t saturated_ticks_[kJoints]{};
};

}  // namespace apprentice::fw
