// The simulated board's devices on one SimWorld.
#pragma once
#include <cstdint>
#include <string>

#include "hal/hal.h"
#include "sim/board/sim_nv_store.h"
#include "sim/glove/sim_glove.h"
#include "sim/robot/sim_arm.h"

namespace apprentice::sim {

/// Everything a firmware needs from the simulated board, built on one SimWorld.
struct SimBoardOptions {
  std::string nv_store_path = "apprentice-sim-nv.bin";
  size_t nv_store_size = 64 * 1024;
  size_t nv_sector_size = 4096;
  uint64_t glove_seed = 1;
  double glove_noise_m = 0.015;
  /// The clock the glove stamps its samples with; nullptr means the world's (SimClock). A
  /// firmware whose clock is not the world's (apprentice-firmware's monotonic clock across
  /// scene loads) must give its own, or glove samples look stale to it.
  const hal::Clock* glove_clock = nullptr;
};

class SimBoard {
 public:
  static constexpr const char* kBoardName = "sim-ur5";
  SimBoard(SimWorld& world, const SimBoardOptions& options = {});
  /// The HAL the firmware runs on; `link` is the transport (sim/link) and must outlive it.
  hal::Hal hal(hal::ByteLink& link);

  SimWorld& world() { return world_; }
  SimClock& clock() { return clock_; }
  SimArm& arm() { return arm_; }
  SimGripper& gripper() { return gripper_; }
  SimGlove& glove() { return glove_; }
  SimNvStore& store() { return store_; }

 private:
  SimWorld& world_;
  SimClock clock_;
  SimArm arm_;
  SimGripper gripper_;
  SimGlove glove_;
  SimNvStore store_;
};

}  // namespace apprentice::sim
