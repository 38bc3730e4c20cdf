// apprentice-firmware in the simulator, unpaced, with its link and sim endpoint connected: the
// robot of the imitation experiment's tests.
#pragma once
#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/sim_process.h"

namespace apprentice::task_robot {

struct UnpacedRobot {
  robot::SimProcess process{options()};  ///< the firmware process (stopped on destruction)
  link::LinkClient client;              ///< its link, handshaken
  link::SimClient sim{process.simUrl()};  ///< its sim endpoint

  UnpacedRobot() { client.open(process.linkUrl()); }

  /// The firmware's options: unpaced (as fast as the simulation runs).
  static robot::SimProcessOptions options() {
    robot::SimProcessOptions o;
    o.speedup = 0.0;
    return o;
  }
};

}  // namespace apprentice::task_robot
