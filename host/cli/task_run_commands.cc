// Task execution on the (simulated) robot: `task run` plans a learned task from the
// configuration the scene camera sees (or, with --perception ground-truth, the simulator
// reports) and executes it, re-planning after F1/F2/F3 failures; `task eval-robot` runs the
// 30-task imitation experiment of thesis section 5.5.2 (Table 5.2,
// host/task_robot/imitation_experiment.h); `task robot-scene` prints the default planner
// scene of the simulated arm.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "host/cli/registry.h"
#include "host/cli/robot_connection.h"
#include "host/cli/report_output.h"
#include "common/error.h"
#include "common/files.h"
#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/sim_process.h"
#include "host/task/task_model.h"
#include "host/task/task_planning.h"
#include "host/task_robot/imitation_experiment.h"
#include "host/task_robot/scene_mapping.h"
#include "host/task_robot/vision_run.h"
#include "proto/task.pb.h"
#include "proto/task_robot_report.pb.h"

namespace apprentice::cli {
namespace {

namespace tr = apprentice::task_robot;

// What the sim endpoint of a robot given by --link is needed for.
constexpr const char* kSimNeededFor = "the task run reads the scene camera and scores with ground truth";

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof(b), f, a);
  return b;
}

std::string runText(const tr::RunResult& r) {
  std::ostringstream t;
  int plan = -1;
  for (const auto& s : r.steps) {
    if (s.plan_index != plan) {
      plan = s.plan_index;
      t << (plan == 0 ? "plan:\n" : "re-plan " + std::to_string(plan) + ":\n");
    }
    t << "  " << s.text << (s.completed ? "" : "  [failed]");
    if (!s.disturbed.empty()) {
      t << "  [disturbed:";
      for (const auto& d : s.disturbed) t << " " << d;
      t << "]";
    }
    t << "\n";
  }
  for (const auto& e : r.events) t << "event: " << e << "\n";
  const bool vision = r.perception == "vision";
  for (size_t i = 0; i < r.objects.size(); ++i) {
    const auto& o = r.objects[i];
    t << o.name << ": " << fmt("%.1f mm", o.position_error_m * 1000) << ", " << fmt("%.2f deg", o.yaw_error_deg)
      << (o.within_tolerance ? "" : "  (outside tolerance)");
    if (vision && i < r.perceived_objects.size())
      t << "  (seen " << fmt("%.1f mm", r.perceived_objects[i].position_error_m * 1000) << ", "
        << fmt("%.2f deg", r.perceived_objects[i].yaw_error_deg) << ")";
    t << "\n";
  }
  if (vision) t << "perception: vision (errors scored with the ground truth read after the run)\n";
  t << (r.success ? "success" : std::string("FAILED (") + tr::outcomeName(r.outcome) + "): " + r.reason) << ", "
    << r.plans << " plan(s), " << r.replans << " re-plan(s), " << fmt("%.1f s", r.sim_time_s) << " of robot time";
  return t.str();
}

struct RunArgs {
  std::string task, scene;
  std::vector<std::string> advice;
  int max_replans = 2;
  bool json = false;
  Connection con;
  PerceptionOptions perception;
};

void addRun(CLI::App* task) {
  auto* c = task->add_subcommand("run", "plan a learned task from the objects' current poses and execute it "
                                        "on the (simulated) robot, re-planning when an object slipped or was moved");
  auto a = std::make_shared<RunArgs>();
  c->add_option("--task", a->task, "task model (the `task learn --out` file)")->required();
  c->add_option("--scene", a->scene, "planner scene (JSON SceneSpec: object types, grasps, workspace, "
                                     "start poses); default: `apprentice task robot-scene`");
  c->add_option("--advice", a->advice, "human advice, e.g. \"tape first\" (repeatable)");
  c->add_option("--max-replans", a->max_replans, "re-plans allowed after the first plan")->capture_default_str();
  c->add_flag("--json", a->json, "print the result as JSON");
  a->con.addOptions(c, true, false);
  a->perception.addOptions(c);
  c->callback([a] {
    tr::checkMaxReplans(a->max_replans);
    const tr::Perception perception = a->perception.check(a->con.link_url);
    a->con.checkLinkAndSim(kSimNeededFor);
    task::Scene scene = a->scene.empty() ? task::sceneFromSpec(tr::robotSceneSpec(), "default robot scene")
                                         : task::loadScene(a->scene);
    google::protobuf::Struct doc;
    readJsonStruct(a->task, doc);
    std::vector<task::ObjectOrder> orders = task::applyTask(scene, task::taskFromJson(doc, a->task));
    for (const auto& adv : a->advice) {
      const auto more = task::parseAdvice(scene, adv);
      orders.insert(orders.end(), more.begin(), more.end());
    }
    const sim::Scene world = tr::simSceneFor(scene);  // validates the jaws fit before starting
    a->con.no_ground_truth = perception == tr::Perception::kVision;
    const bool own = a->con.openWithSim(kSimNeededFor);
    link::SimClient& sim = *a->con.sim_client;
    if (own) sim.loadScene(world);
    tr::RunOptions opt;
    opt.max_replans = a->max_replans;
    const auto t0 = std::chrono::steady_clock::now();
    tr::RunResult r;
    if (perception == tr::Perception::kVision) {
      // The objects are taught standing where the scene puts them at the start.
      const tr::VisionSetup setup = tr::setUpVision(sim, world, a->perception.sources);
      r = tr::runTaskWithVision(*a->con.client, sim, scene, orders, setup, opt);
    } else {
      r = tr::runTask(*a->con.client, sim, scene, orders, opt);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tr::TaskRunReport report = tr::runReport(r);
    report.set_wall_time_s(wall);
    printReport(report, a->json, runText(r));
    if (!r.success) throw Error(std::string("task run failed (") + tr::outcomeName(r.outcome) + "): " + r.reason);
  });
}

std::string imitationText(const tr::ImitationReport& r) {
  std::ostringstream s;
  const int n = r.table().values_size();
  s << "source \\ target";
  for (int j = 0; j < n; ++j) s << "\t" << j + 1;
  s << "\n";
  for (int i = 0; i < n; ++i) {
    s << i + 1;
    for (const auto& cell : r.table().values(i).list_value().values()) s << "\t" << cell.string_value();
    s << "\n";
  }
  for (const auto& t : r.runs())
    if (!t.run().success())
      s << t.source() << " -> " << t.target() << " " << t.run().outcome() << ": " << t.run().reason().value() << "\n";
  s << r.successes() << " of " << r.tasks() << " tasks succeeded";
  for (const auto& [k, v] : std::map<std::string, uint32_t>(r.outcomes().begin(), r.outcomes().end()))
    s << ", " << k << " " << v;
  s << "; " << r.replans() << " re-plans; " << fmt("%.0f s", r.sim_time_s()) << " of robot time; perception "
    << r.perception();
  return s.str();
}

void addEval(CLI::App* task) {
  auto* c = task->add_subcommand("eval-robot", "the imitation experiment of section 5.5.2 (Table 5.2): six "
                                               "configurations of three objects, each reconfigured into the others");
  auto con = std::make_shared<Connection>();
  auto json_output = std::make_shared<bool>(false);
  auto tasks = std::make_shared<std::string>();
  auto options = std::make_shared<tr::ImitationOptions>();
  con->addOptions(c, true, false);
  c->add_option("--tasks", *tasks, "only these SOURCE-TARGET pairs (1-based), e.g. 1-2,5-3; default all 30");
  c->add_option("--max-replans", options->max_replans, "re-plans allowed per task")->capture_default_str();
  c->add_flag("--json", *json_output, "print the result as JSON");
  auto perception = std::make_shared<PerceptionOptions>();
  perception->addOptions(c);
  c->callback([=] {
    if (!tasks->empty()) options->tasks = tr::parseTaskPairs(*tasks);
    options->perception = perception->check();
    options->vision_sources = perception->sources;
    tr::validateImitationOptions(*options);  // before a simulator starts
    con->checkLinkAndSim(kSimNeededFor);
    auto progress = [](const tr::ExperimentTask& t) {
      std::cerr << "task " << t.source + 1 << " -> " << t.target + 1 << ": " << tr::outcomeName(t.result.outcome)
                << (t.result.replans ? " (" + std::to_string(t.result.replans) + " re-plans)" : "")
                << (t.result.reason.empty() ? "" : ": " + t.result.reason) << "\n";
    };
    tr::ImitationReport r;
    if (options->perception == tr::Perception::kVision) {
      // Every task needs a simulator that refuses ground truth until its run is over.
      if (!con->link_url.empty())
        throw Error("--perception vision starts a simulator of its own for each task (ground truth refused "
                    "until the task is scored); --link works with --perception ground-truth");
      r = tr::runVisionImitationEvaluation(tr::simulatorOptions(tr::Perception::kVision, con->speedup), *options,
                                           progress);
    } else {
      con->openWithSim(kSimNeededFor);
      r = tr::runImitationEvaluation(*con->client, *con->sim_client, *options, progress);
    }
    printReport(r, *json_output, imitationText(r));
  });
}

void addRobotScene(CLI::App* task) {
  auto* c = task->add_subcommand("robot-scene", "print the planner scene of the simulated arm (the default "
                                                "--scene of task run)");
  auto out = std::make_shared<std::string>();
  c->add_option("--out", *out, "write it to this file instead");
  c->callback([out] {
    const std::string text = toJson(tr::robotSceneSpec());
    if (out->empty()) std::cout << text << "\n";
    else writeFileAtomic(*out, text + "\n");
  });
}

CommandRegistrar reg([](CLI::App& root) {
  CLI::App* task = subcommandGroup(root, "task", "task-level learning and planning (thesis ch. 5)");
  addRun(task);
  addEval(task);
  addRobotScene(task);
});

}  // namespace
}  // namespace apprentice::cli
