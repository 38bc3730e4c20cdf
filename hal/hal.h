// All devices of one board, passed to the firmware by reference (no global hal object).
#pragma once
#include "hal/arm.h"
#include "hal/byte_link.h"
#include "hal/clock.h"
#include "hal/glove.h"
#include "hal/gripper.h"
#include "hal/nv_store.h"

namespace apprentice::hal {

struct Hal {
  Clock& clock;
  Arm& arm;
  Gripper& gripper;
  Glove& glove;
  ByteLink& link;
  NvStore& store;
  const char* board;  ///< name reported in Hello, e.g. "sim-ur5"
};

}  // namespace apprentice::hal
