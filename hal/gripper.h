// A parallel-jaw gripper with one force-controlled actuator driving both jaws symmetrically.
#pragma once
#include "hal/status.h"

namespace apprentice::hal {

struct GripperReading {
  double width_m;      ///< distance between the jaw pads
  double velocity_m_s; ///< rate of change of width_m (positive opening)
  double force_n;      ///< measured squeeze force between the pads (0 without contact)
  double current_a;    ///< actuator current, if the backend measures it (else 0)
};

struct GripperLimits {
  double width_min_m;
  double width_max_m;
  double force_max_n;
};

class Gripper {
 public:
  virtual ~Gripper() = default;
  virtual Status read(GripperReading& out) = 0;
  /// Commands the actuator force (N): positive opens, negative closes (squeezes).
  virtual Status writeForce(double force_n) = 0;
  virtual Status limits(GripperLimits& out) const = 0;
};

}  // namespace apprentice::hal
