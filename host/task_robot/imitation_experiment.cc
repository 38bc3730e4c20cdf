#include "host/task_robot/imitation_experiment.h"

#include <cmath>

#include "common/error.h"
#include "proto/task.pb.h"

namespace apprentice::task_robot {

namespace {
task::Pose2 P(double x, double y, double th_deg) { return {x, y, th_deg * M_PI / 180.0}; }
}  // namespace

std::vector<Configuration> imitationConfigurations() {
  return {
      // 1: a row along y.
      {{P(-0.56, -0.20, 0), P(-0.56, -0.05, 0), P(-0.56, 0.10, 0)}},
      // 2: the same row shifted by one place (a cycle: needs a free location).
      {{P(-0.56, -0.05, 90), P(-0.56, 0.10, 0), P(-0.56, -0.20, 0)}},
      // 3: a row nearer the base, the block turned.
      {{P(-0.40, -0.20, 0), P(-0.40, -0.05, 45), P(-0.40, 0.10, 0)}},
      // 4: mixed rows.
      {{P(-0.40, -0.05, 0), P(-0.56, -0.20, 90), P(-0.40, 0.10, 30)}},
      // 5: box far left, turned.
      {{P(-0.48, 0.12, -30), P(-0.40, -0.20, 0), P(-0.56, -0.05, 0)}},
      // 6: a triangle.
      {{P(-0.56, 0.10, 0), P(-0.40, 0.10, -45), P(-0.48, -0.12, 15)}},
  };
}

task::Scene imitationScene(int source, int target) {
  const auto configs = imitationConfigurations();
  const int n = static_cast<int>(configs.size());
  if (source < 0 || source >= n || target < 0 || target >= n)
    throw Error("configuration index out of range (1 to " + std::to_string(n) + ")");
  task::Scene scene = task::sceneFromSpec(robotSceneSpec(), "robot scene");
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    scene.objects[i].pose = configs[source].poses.at(i);
    scene.objects[i].target = configs[target].poses.at(i);
  }
  return scene;
}

ExperimentResult runImitationExperiment(link::LinkClient& link, link::SimClient& sim,
                                        const RunOptions& options,
                                        const std::vector<std::pair<int, int>>& pairs_in,
                                        const std::function<void(const ExperimentTask&)>& progress) {
  std::vector<std::pair<int, int>> pairs = pairs_in;
  const int n = static_cast<int>(imitationConfigurations().size());
  if (pairs.empty())
    for (int s = 0; s < n; ++s)
      for (int t = 0; t < n; ++t)
        if (s != t) pairs.push_back({s, t});
  ExperimentResult out;
  for (const auto& [s, t] : pairs) {
    task::Scene scene = imitationScene(s, t);
    sim.loadScene(simSceneFor(scene));
    // A fault latched by an earlier task (e.g. the link watchdog) must not fail the others:
    // clear it, as an operator would before the next task.
    link::Envelope reset;
    reset.mutable_reset();
    const link::CommandAck ack = link.command(reset);
    if (ack.result() != link::RESULT_OK) throw Error("the firmware refused reset before task " +
                                                     std::to_string(s + 1) + " -> " + std::to_string(t + 1) +
                                                     ": " + ack.detail());
    ExperimentTask et;
    et.source = s;
    et.target = t;
    et.result = runTask(link, sim, scene, {}, options);
    out.successes += et.result.success ? 1 : 0;
    out.outcomes[outcomeName(et.result.outcome)]++;
    out.replans += et.result.replans;
    out.sim_time_s += et.result.sim_time_s;
    out.tasks.push_back(et);
    if (progress) progress(out.tasks.back());
  }
  return out;
}

}  // namespace apprentice::task_robot
