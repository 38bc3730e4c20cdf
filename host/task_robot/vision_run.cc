#include "host/task_robot/vision_run.h"

#include "common/error.h"
#include "host/robot/sim_camera.h"

namespace apprentice::task_robot {

SimulatedRobot::SimulatedRobot(const robot::SimProcessOptions& options)
    : process(options), sim(process.simUrl()) {
  link.open(process.linkUrl());
}

robot::SimProcessOptions simulatorOptions(Perception perception, double speedup) {
  robot::SimProcessOptions o;
  o.speedup = speedup;
  if (perception == Perception::kVision) o.extra_args.push_back("--no-ground-truth");
  return o;
}

RunResult runTaskWithVision(link::LinkClient& link, link::SimClient& sim, const task::Scene& scene,
                            const std::vector<task::ObjectOrder>& orders, const VisionSetup& setup,
                            const RunOptions& options) {
  std::vector<std::string> names;
  for (const auto& ob : scene.objects) names.push_back(ob.name);
  robot::requireModels(setup, names);
  robot::SimCamera camera(sim, "scene");
  VisionObserver observer(link, camera, setup.calibration, setup.models);
  RunOptions o = options;
  o.observer = &observer;
  RunResult r = runTask(link, sim, scene, orders, o);
  // The run is over: only now is the simulator asked where things really are.
  robot::revealGroundTruth(sim);
  scoreWithGroundTruth(r, scene, sim.getPoses(), options.tolerance);
  return r;
}

}  // namespace apprentice::task_robot
