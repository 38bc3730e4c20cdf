// Task runs with the robot's own eyes (thesis 5.5.2 with 5.3.1): the scene camera calibrated
// on the cleared table, the task's objects taught once by the camera, every run observed by
// the camera alone on a simulator that refuses ground truth, and ground truth revealed only
// after the run, to score it.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/sim_process.h"
#include "host/robot/vision_setup.h"
#include "host/task_robot/task_execution.h"

namespace apprentice::task_robot {

// The robot library's perception choice and vision set-up, under the names task runs use.
using robot::parsePerception;
using robot::Perception;
using robot::perceptionName;
using robot::VisionSetup;
using robot::VisionSetupSources;
using robot::checkVisionSetupSources;
using robot::setUpVision;

/// A simulated robot of its own: apprentice-firmware started with `options`, its link
/// handshaken and its sim endpoint connected. Stopped on destruction.
struct SimulatedRobot {
  explicit SimulatedRobot(const robot::SimProcessOptions& options);
  robot::SimProcess process;
  link::LinkClient link;
  link::SimClient sim;
};

/// The firmware options of a simulated robot for a perception run: `speedup` (0 unpaced)
/// and, for vision, --no-ground-truth.
robot::SimProcessOptions simulatorOptions(Perception perception, double speedup);

/// Runs the task (runTask) with the scene camera as observer, on a robot whose simulator may
/// refuse ground truth; afterwards reveals the ground truth and scores the run with it
/// (scoreWithGroundTruth). `options.observer` is ignored. Throws what runTask throws, and
/// (requireModels) when an object of the scene has no model, saying why.
RunResult runTaskWithVision(link::LinkClient& link, link::SimClient& sim, const task::Scene& scene,
                            const std::vector<task::ObjectOrder>& orders, const VisionSetup& setup,
                            const RunOptions& options = {});

}  // namespace apprentice::task_robot
