#include "host/task_robot/imitation_experiment.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/error.h"
#include "host/common/report_values.h"
#include "proto/task.pb.h"

namespace apprentice::task_robot {

namespace {
task::Pose2 P(double x, double y, double th_deg) { return {x, y, th_deg * M_PI / 180.0}; }

void countTask(ExperimentResult& out, const ExperimentTask& et) {
  out.successes += et.result.success ? 1 : 0;
  out.outcomes[outcomeName(et.result.outcome)]++;
  out.replans += et.result.replans;
  out.sim_time_s += et.result.sim_time_s;
  out.tasks.push_back(et);
}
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
    countTask(out, et);
    if (progress) progress(out.tasks.back());
  }
  return out;
}

std::vector<std::pair<int, int>> parseTaskPairs(const std::string& text) {
  std::vector<std::pair<int, int>> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int s = 0, t = 0;
    char extra = 0;
    if (std::sscanf(item.c_str(), "%d-%d%c", &s, &t, &extra) != 2)
      throw Error("--tasks: '" + item + "' is not SOURCE-TARGET, e.g. 1-2");
    out.push_back({s, t});
  }
  if (out.empty()) throw Error("--tasks: give SOURCE-TARGET pairs, e.g. 1-2,3-4");
  return out;
}

void validateImitationOptions(const ImitationOptions& o) {
  checkMaxReplans(o.max_replans);
  const int n = static_cast<int>(imitationConfigurations().size());
  for (const auto& [s, t] : o.tasks)
    if (s < 1 || s > n || t < 1 || t > n || s == t)
      throw Error("--tasks: '" + std::to_string(s) + "-" + std::to_string(t) +
                  "' is not SOURCE-TARGET with two different configurations 1.." + std::to_string(n));
}

namespace {

// Table 5.2's report of the tasks run.
ImitationReport imitationReport(const ExperimentResult& res, double wall_s, Perception perception) {
  const int n = static_cast<int>(imitationConfigurations().size());
  const int total = static_cast<int>(res.tasks.size());
  std::vector<std::vector<std::string>> table(n, std::vector<std::string>(n, "-"));
  for (const auto& t : res.tasks) table[t.source][t.target] = outcomeName(t.result.outcome);
  ImitationReport r;
  r.set_tasks(static_cast<uint32_t>(total));
  r.set_successes(static_cast<uint32_t>(res.successes));
  r.set_success_rate(total ? static_cast<double>(res.successes) / total : 0.0);
  for (const auto& [k, v] : res.outcomes) (*r.mutable_outcomes())[k] = static_cast<uint32_t>(v);
  r.set_replans(static_cast<uint32_t>(res.replans));
  r.set_sim_time_s(res.sim_time_s);
  r.set_wall_time_s(wall_s);
  *r.mutable_table() = report::stringRows(table);
  for (const auto& t : res.tasks) {
    ImitationRun* run = r.add_runs();
    *run->mutable_run() = runReport(t.result);
    run->set_source(static_cast<uint32_t>(t.source + 1));
    run->set_target(static_cast<uint32_t>(t.target + 1));
  }
  r.set_perception(perceptionName(perception));
  return r;
}

std::vector<std::pair<int, int>> zeroBasedPairs(const ImitationOptions& o) {
  std::vector<std::pair<int, int>> pairs;
  for (const auto& [s, t] : o.tasks) pairs.push_back({s - 1, t - 1});
  if (pairs.empty()) {
    const int n = static_cast<int>(imitationConfigurations().size());
    for (int s = 0; s < n; ++s)
      for (int t = 0; t < n; ++t)
        if (s != t) pairs.push_back({s, t});
  }
  return pairs;
}

}  // namespace

ImitationReport runImitationEvaluation(link::LinkClient& link, link::SimClient& sim, const ImitationOptions& o,
                                       const std::function<void(const ExperimentTask&)>& progress) {
  validateImitationOptions(o);
  if (o.perception != Perception::kGroundTruth)
    throw Error("runImitationEvaluation reads ground truth: use runVisionImitationEvaluation for vision");
  RunOptions opt;
  opt.max_replans = o.max_replans;
  const auto t0 = std::chrono::steady_clock::now();
  const ExperimentResult res = runImitationExperiment(link, sim, opt, zeroBasedPairs(o), progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return imitationReport(res, wall, Perception::kGroundTruth);
}

ImitationReport runVisionImitationEvaluation(const robot::SimProcessOptions& simulator, const ImitationOptions& o,
                                             const std::function<void(const ExperimentTask&)>& progress) {
  validateImitationOptions(o);
  if (o.perception != Perception::kVision)
    throw Error("runVisionImitationEvaluation runs with vision: use runImitationEvaluation for ground truth");
  checkVisionSetupSources(o.vision_sources);
  const auto t0 = std::chrono::steady_clock::now();
  VisionSetup setup;
  {
    // The objects are taught once, standing at configuration 1 (the robot scene's start).
    SimulatedRobot teacher(simulator);
    setup = setUpVision(teacher.sim, simSceneFor(imitationScene(0, 1)), o.vision_sources);
  }
  RunOptions opt;
  opt.max_replans = o.max_replans;
  ExperimentResult res;
  for (const auto& [s, t] : zeroBasedPairs(o)) {
    // A simulator of its own per task: it refuses ground truth until this task's run is over.
    SimulatedRobot robot(simulator);
    const task::Scene scene = imitationScene(s, t);
    robot.sim.loadScene(simSceneFor(scene));
    ExperimentTask et;
    et.source = s;
    et.target = t;
    et.result = runTaskWithVision(robot.link, robot.sim, scene, {}, setup, opt);
    countTask(res, et);
    if (progress) progress(res.tasks.back());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return imitationReport(res, wall, Perception::kVision);
}

}  // namespace apprentice::task_robot
