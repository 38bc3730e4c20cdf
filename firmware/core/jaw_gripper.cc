#include "firmware/core/jaw_gripper.h"

#include <math.h>
#include <string.h>

namespace apprentice::fw {

namespace {
bool finite(float v) { return isfinite(v); }
}  // namespace

void JawGripper::init(hal::Gripper* gripper) {
  gripper_ = gripper;
  hal::GripperLimits gl;
  if (gripper_ && gripper_->limits(gl) == hal::Status::kOk) control_.configure(gl);
}

bool JawGripper::sense(double dt_s) {
  if (!gripper_ || gripper_->read(reading_) != hal::Status::kOk) return false;
  // A first-order filter of the width's differences; the backend's own speed is not trusted.
  if (width_valid_) {
    const double raw = (reading_.width_m - width_prev_m_) / dt_s;
    speed_m_s_ += 0.2 * (raw - speed_m_s_);
  }
  width_prev_m_ = reading_.width_m;
  width_valid_ = true;
  reading_.velocity_m_s = speed_m_s_;
  return true;
}

void JawGripper::update(double dt_s) {
  if (gripper_) gripper_->writeForce(control_.update(reading_, dt_s));
}

CommandResult JawGripper::command(uint32_t seq, const apprentice_link_GripperCommand& g, const ParamTable& params) {
  if (!gripper_) return refused(apprentice_link_Result_RESULT_NOT_SUPPORTED, "this board has no gripper");
  if (!finite(g.width_m) || !finite(g.force_n) || g.force_n < 0.0f)
    return refused(apprentice_link_Result_RESULT_INVALID, "width and force must be finite, force >= 0");
  const double force = g.force_n == 0.0f ? params.get(Param::kGripForce_n) : g.force_n;
  // nanopb stores whatever number arrived in the enum field; reading an enum outside its
  // enumerators' range is undefined, so the number is read as the integer it is.
  // (Its size is the compiler's: 1 byte with ARM EABI's short enums, 4 on x86-64.)
  __underlying_type(apprentice_link_GripperCommand_Mode) mode = 0;  // the compiler's builtin: no <type_traits>
  static_assert(sizeof(mode) == sizeof(g.mode), "the enum's underlying type has the enum's size");
  memcpy(&mode, &g.mode, sizeof(mode));
  switch (static_cast<int>(mode)) {
    case apprentice_link_GripperCommand_Mode_MODE_OPEN:
      control_.open();
      break;
    case apprentice_link_GripperCommand_Mode_MODE_CLOSE:
      control_.close(force);
      break;
    case apprentice_link_GripperCommand_Mode_MODE_POSITION:
      if (g.width_m < 0.0f || g.width_m > 0.2f)
        return refused(apprentice_link_Result_RESULT_INVALID, "width out of range");
      control_.position(g.width_m, force);
      break;
    default:
      return refused(apprentice_link_Result_RESULT_INVALID, "unknown gripper mode");
  }
  seq_ = seq;
  return accepted();
}

}  // namespace apprentice::fw
