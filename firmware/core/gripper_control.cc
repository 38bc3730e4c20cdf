#include "firmware/core/gripper_control.h"

#include <math.h>

namespace apprentice::fw {

namespace {
constexpr double kCloseSpeed_m_s = 0.08;   // approach speed while closing
constexpr double kOpenForce_n = 30.0;
constexpr double kContactForce_n = 2.0;    // measured squeeze force that means contact
constexpr double kStallSpeed_m_s = 0.002;  // slower than this while pushing: blocked
constexpr double kStallTime_s = 0.05;
constexpr double kSettleTime_s = 0.15;
constexpr double kVelGain = 1000.0;        // N per m/s of speed error
constexpr double kPosGain = 2000.0;        // N per m of width error
constexpr double kPosDamp = 80.0;
double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }
}  // namespace

void GripperControl::configure(const hal::GripperLimits& l) noexcept { limits_ = l; }

void GripperControl::open() noexcept {
  mode_ = Mode::kOpen;
  contact_ = false;
  moving_ = true;
  settle_s_ = 0.0;
}

void GripperControl::close(double force_n) noexcept {
  mode_ = Mode::kClose;
  force_n_ = clampd(force_n, 1.0, limits_.force_max_n);
  contact_ = false;
  moving_ = true;
  stall_s_ = settle_s_ = 0.0;
}

void GripperControl::position(double width_m, double force_n) noexcept {
  mode_ = Mode::kPosition;
  target_m_ = clampd(width_m, limits_.width_min_m, limits_.width_max_m);
  force_n_ = clampd(force_n, 1.0, limits_.force_max_n);
  contact_ = false;
  moving_ = true;
  stall_s_ = settle_s_ = 0.0;
}

void GripperControl::hold() noexcept {
  moving_ = false;
  if (mode_ != Mode::kIdle && !contact_) mode_ = Mode::kIdle;
}

double GripperControl::update(const hal::GripperReading& r, double dt) noexcept {
  switch (mode_) {
    case Mode::kIdle:
      return hold_n_ = 0.0;
    case Mode::kOpen: {
      if (r.width_m >= limits_.width_max_m - 0.001 && fabs(r.velocity_m_s) < kStallSpeed_m_s) {
        settle_s_ += dt;
        if (settle_s_ > kSettleTime_s) moving_ = false;
      }
      return hold_n_ = kOpenForce_n;
    }
    case Mode::kClose: {
      if (!contact_) {
        const bool pressed = r.force_n > kContactForce_n;
        const bool stalled = fabs(r.velocity_m_s) < kStallSpeed_m_s &&
                             r.width_m > limits_.width_min_m + 0.002;
        stall_s_ = stalled ? stall_s_ + dt : 0.0;
        if (pressed || stall_s_ > kStallTime_s) contact_ = true;
        if (r.width_m <= limits_.width_min_m + 0.0005) {
          // Closed on nothing.
          settle_s_ += dt;
          if (settle_s_ > kSettleTime_s) moving_ = false;
          return hold_n_ = -force_n_;
        }
        if (!contact_) {
          const double f = kVelGain * (-kCloseSpeed_m_s - r.velocity_m_s);
          return hold_n_ = clampd(f, -force_n_, force_n_);
        }
      }
      // Squeeze: the actuator force is the grip force in steady state.
      settle_s_ += dt;
      if (settle_s_ > kSettleTime_s) moving_ = false;
      return hold_n_ = -force_n_;
    }
    case Mode::kPosition: {
      const double err = target_m_ - r.width_m;
      if (r.force_n > kContactForce_n && err < 0.0) contact_ = true;
      if (fabs(err) < 0.001 && fabs(r.velocity_m_s) < kStallSpeed_m_s) {
        settle_s_ += dt;
        if (settle_s_ > kSettleTime_s) moving_ = false;
      } else if (contact_ && fabs(r.velocity_m_s) < kStallSpeed_m_s) {
        settle_s_ += dt;
        if (settle_s_ > kSettleTime_s) moving_ = false;
      }
      const double f = kPosGain * err - kPosDamp * r.velocity_m_s;
      return hold_n_ = clampd(f, -force_n_, force_n_);
    }
  }
  return 0.0;
}

}  // namespace apprentice::fw
