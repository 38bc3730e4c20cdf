// Task execution on the (simulated) robot: `task run` plans a learned task from the
// configuration the simulator reports and executes it, re-planning after F2/F3 failures;
// `task eval-robot` runs the 30-task imitation experiment of thesis section 5.5.2 (Table
// 5.2, host/task_robot/imitation_experiment.h); `task robot-scene` prints the default
// planner scene of the simulated arm.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "host/cli/registry.h"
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
#include "proto/task.pb.h"
#include "proto/task_robot_report.pb.h"

namespace apprentice::cli {
namespace {

namespace tr = apprentice::task_robot;

// Where the robot is: a simulator started here, or a firmware given by --link and --sim.
struct RobotConnection {
  std::string link_url, sim_url;
  double speedup = 1.0;
  std::unique_ptr<robot::SimProcess> process;
  std::unique_ptr<link::LinkClient> client;
  std::unique_ptr<link::SimClient> sim;

  void addOptions(CLI::App* c) {
    c->add_option("--link", link_url, "firmware link URL; without it a simulated robot is started");
    c->add_option("--sim", sim_url, "sim-only endpoint URL of that firmware (ground-truth poses)");
    c->add_option("--speedup", speedup, "embedded simulator: sim time per wall time (0 = unpaced)")
        ->capture_default_str();
  }
  void check() const {
    if (!std::isfinite(speedup) || speedup < 0) throw Error("--speedup must be >= 0");
    if (!link_url.empty() && sim_url.empty())
      throw Error("--link needs --sim URL too: the task run reads ground-truth object poses");
    if (link_url.empty() && !sim_url.empty()) throw Error("--sim needs --link URL of the same firmware");
  }
  /// True when this started the simulator (so the scene may be loaded into it).
  bool open() {
    check();
    const bool own = link_url.empty();
    if (own) {
      robot::SimProcessOptions o;
      o.speedup = speedup;
      process = std::make_unique<robot::SimProcess>(o);
      link_url = process->linkUrl();
      sim_url = process->simUrl();
    }
    client = std::make_unique<link::LinkClient>();
    client->open(link_url);
    sim = std::make_unique<link::SimClient>(sim_url);
    return own;
  }
};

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
  for (const auto& o : r.objects)
    t << o.name << ": " << fmt("%.1f mm", o.position_error_m * 1000) << ", " << fmt("%.2f deg", o.yaw_error_deg)
      << (o.within_tolerance ? "" : "  (outside tolerance)") << "\n";
  t << (r.success ? "success" : std::string("FAILED (") + tr::outcomeName(r.outcome) + "): " + r.reason) << ", "
    << r.plans << " plan(s), " << r.replans << " re-plan(s), " << fmt("%.1f s", r.sim_time_s) << " of robot time";
  return t.str();
}

struct RunArgs {
  std::string task, scene;
  std::vector<std::string> advice;
  int max_replans = 2;
  bool json = false;
  RobotConnection con;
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
  a->con.addOptions(c);
  c->callback([a] {
    tr::checkMaxReplans(a->max_replans);
    a->con.check();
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
    const bool own = a->con.open();
    if (own) a->con.sim->loadScene(world);
    tr::RunOptions opt;
    opt.max_replans = a->max_replans;
    const auto t0 = std::chrono::steady_clock::now();
    const tr::RunResult r = tr::runTask(*a->con.client, *a->con.sim, scene, orders, opt);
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
  s << "; " << r.replans() << " re-plans; " << fmt("%.0f s", r.sim_time_s()) << " of robot time";
  return s.str();
}

void addEval(CLI::App* task) {
  auto* c = task->add_subcommand("eval-robot", "the imitation experiment of section 5.5.2 (Table 5.2): six "
                                               "configurations of three objects, each reconfigured into the others");
  auto con = std::make_shared<RobotConnection>();
  auto json_output = std::make_shared<bool>(false);
  auto tasks = std::make_shared<std::string>();
  auto options = std::make_shared<tr::ImitationOptions>();
  con->addOptions(c);
  c->add_option("--tasks", *tasks, "only these SOURCE-TARGET pairs (1-based), e.g. 1-2,5-3; default all 30");
  c->add_option("--max-replans", options->max_replans, "re-plans allowed per task")->capture_default_str();
  c->add_flag("--json", *json_output, "print the result as JSON");
  c->callback([=] {
    if (!tasks->empty()) options->tasks = tr::parseTaskPairs(*tasks);
    tr::validateImitationOptions(*options);  // before a simulator starts
    con->check();
    con->open();
    const tr::ImitationReport r =
        tr::runImitationEvaluation(*con->client, *con->sim, *options, [](const tr::ExperimentTask& t) {
          std::cerr << "task " << t.source + 1 << " -> " << t.target + 1 << ": " << tr::outcomeName(t.result.outcome)
                    << (t.result.replans ? " (" + std::to_string(t.result.replans) + " re-plans)" : "")
                    << (t.result.reason.empty() ? "" : ": " + t.result.reason) << "\n";
        });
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
