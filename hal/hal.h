// All devices of one board, passed to the firmware by reference (no global hal object).
//
// Every board has a clock, a link to the host and non-volatile memory, and may have a
// random source. The other devices are
// optional slots, in the manner of ArduPilot's AP_HAL: a board fills the ones it has and leaves
// the rest null, and the firmware serves a command for an absent device with "not supported".
// A new kind of device is one more slot here and one more part of the firmware; no other
// device's code changes.
#pragma once
#include "hal/arm.h"
#include "hal/byte_link.h"
#include "hal/clock.h"
#include "hal/glove.h"
#include "hal/gripper.h"
#include "hal/nv_store.h"
#include "hal/random.h"

namespace apprentice::hal {

/// The optional devices of a board; nullptr means the board has none.
struct Devices {
  Arm* arm = nullptr;          ///< the 6-DoF arm's drives and encoders
  Gripper* gripper = nullptr;  ///< a parallel-jaw gripper on the arm's flange
  Glove* glove = nullptr;      ///< the data glove's trackers (teleoperation, demonstrations)
};

struct Hal {
  Clock& clock;
  ByteLink& link;
  NvStore& store;
  Devices devices;
  const char* board;  ///< name reported in Hello, e.g. "sim-ur5"
  /// Random bytes for the authenticated link's nonces; a board without one can serve only
  /// an unauthenticated link.
  Random* random = nullptr;
};

}  // namespace apprentice::hal
