#include "firmware/core/safety.h"

#include <math.h>

#include "firmware/core/workspace.h"

namespace apprentice::fw {

bool Safety::latch(apprentice_link_FaultCode code) {
  const uint32_t bit = 1u << code;
  if (faults_ & bit) return false;
  faults_ |= bit;
  return true;
}

void Safety::estop() {
  estop_ = true;
  faults_ |= 1u << apprentice_link_FaultCode_FAULT_ESTOP;
}

void Safety::reset() {
  estop_ = false;
  faults_ = 0;
  for (auto& s : saturated_ticks_) s = 0;
}

const char* Safety::refusal() const {
  if (estop_) return "e-stop latched: send Reset";
  if (faults_ != 0) return "fault latched: send Reset";
  return nullptr;
}

void Safety::check(const ArmIo& arm, const ParamTable& params, bool moving, uint64_t silence_us,
                   FaultReporter& report) {
  if (!arm.sensed()) return;
  for (int i = 0; i < kJoints; ++i) {
    if (arm.q()[i] < arm.qMin()[i] || arm.q()[i] > arm.qMax()[i])
      report.raise(apprentice_link_FaultCode_FAULT_JOINT_LIMIT, i, arm.q()[i], "joint beyond its limit");
    if (fabs(arm.qd()[i]) > kVelocityFaultFactor * arm.vMax()[i])
      report.raise(apprentice_link_FaultCode_FAULT_VELOCITY_LIMIT, i, arm.qd()[i], "joint too fast");
  }
  if (!insideWorkspace(params, arm.tool().translation(), kWorkspaceMargin_m))
    report.raise(apprentice_link_FaultCode_FAULT_WORKSPACE_LIMIT, 0, arm.tool().translation().z(),
                 "tool left the workspace");
  if (moving && silence_us > static_cast<uint64_t>(params.get(Param::kWatchdog_ms) * 1000.0f))
    report.raise(apprentice_link_FaultCode_FAULT_WATCHDOG, 0, silence_us * 1e-3, "link silent while moving");
}

void Safety::countSaturation(unsigned saturated_bits, const Vector6d& tau_nm, FaultReporter& report) {
  for (int i = 0; i < kJoints; ++i) {
    saturated_ticks_[i] = (saturated_bits >> i) & 1u ? saturated_ticks_[i] + 1 : 0;
    if (saturated_ticks_[i] > kSaturationFaultTicks)
      report.raise(apprentice_link_FaultCode_FAULT_TORQUE_LIMIT, i, tau_nm[i], "torque saturated");
  }
}

}  // namespace apprentice::fw
