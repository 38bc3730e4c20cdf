// Task execution on the (simulated) robot: `task run` plans a learned task from the
// configuration the simulator reports and executes it, re-planning after F2/F3 failures;
// `task eval-robot` runs the 30-task imitation experiment of thesis section 5.5.2 (Table
// 5.2); `task robot-scene` prints the default planner scene of the simulated arm.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "host/cli/registry.h"
#include "common/error.h"
#include "common/files.h"
#include "host/common/json_out.h"
#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/sim_process.h"
#include "host/task/task_model.h"
#include "host/task/task_planning.h"
#include "host/task_robot/imitation_experiment.h"
#include "host/task_robot/scene_mapping.h"
#include "proto/task.pb.h"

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

json::Value runJson(const tr::RunResult& r, double wall_s) {
  json::Object o;
  json::set(o, "success", json::boolean(r.success));
  json::set(o, "outcome", json::string(tr::outcomeName(r.outcome)));
  json::set(o, "reason", r.reason.empty() ? json::null() : json::string(r.reason));
  json::set(o, "plans", json::number(r.plans));
  json::set(o, "replans", json::number(r.replans));
  std::vector<json::Value> steps;
  for (const auto& s : r.steps) {
    json::Object j;
    json::set(j, "plan", json::number(s.plan_index));
    json::set(j, "op", json::string(s.op));
    json::set(j, "object", json::string(s.object));
    json::set(j, "location", json::string(s.location));
    json::set(j, "grasp", json::string(s.grasp));
    json::set(j, "x", json::number(s.location_pose.x_m));
    json::set(j, "y", json::number(s.location_pose.y_m));
    json::set(j, "theta_deg", json::number(s.location_pose.theta_rad * 180 / M_PI));
    json::set(j, "completed", json::boolean(s.completed));
    std::vector<json::Value> d;
    for (const auto& n : s.disturbed) d.push_back(json::string(n));
    json::set(j, "disturbed", json::array(d));
    steps.push_back(json::object(j));
  }
  json::set(o, "steps", json::array(steps));
  std::vector<json::Value> objs;
  for (const auto& ob : r.objects) {
    json::Object j;
    json::set(j, "name", json::string(ob.name));
    json::set(j, "position_error_m", json::number(ob.position_error_m));
    json::set(j, "yaw_error_deg", json::number(ob.yaw_error_deg));
    json::set(j, "within_tolerance", json::boolean(ob.within_tolerance));
    json::set(j, "final", json::numbers({ob.final_pose.x_m, ob.final_pose.y_m, ob.final_pose.theta_rad * 180 / M_PI}));
    json::set(j, "target", json::numbers({ob.target.x_m, ob.target.y_m, ob.target.theta_rad * 180 / M_PI}));
    objs.push_back(json::object(j));
  }
  json::set(o, "objects", json::array(objs));
  std::vector<json::Value> ev;
  for (const auto& e : r.events) ev.push_back(json::string(e));
  json::set(o, "events", json::array(ev));
  json::set(o, "sim_time_s", json::number(r.sim_time_s));
  if (wall_s >= 0) json::set(o, "wall_time_s", json::number(wall_s));
  return json::object(o);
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
    if (a->max_replans < 0 || a->max_replans > 20) throw Error("--max-replans must be in [0, 20]");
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
    json::Object o = runJson(r, wall).struct_value();
    emit(a->json, json::print(o), runText(r));
    if (!r.success) throw Error(std::string("task run failed (") + tr::outcomeName(r.outcome) + "): " + r.reason);
  });
}

std::vector<std::pair<int, int>> parsePairs(const std::string& text, int n) {
  std::vector<std::pair<int, int>> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    int s = 0, t = 0;
    char extra = 0;
    if (std::sscanf(item.c_str(), "%d-%d%c", &s, &t, &extra) != 2 || s < 1 || s > n || t < 1 || t > n || s == t)
      throw Error("--tasks: '" + item + "' is not SOURCE-TARGET with two different configurations 1.." +
                  std::to_string(n));
    out.push_back({s - 1, t - 1});
  }
  if (out.empty()) throw Error("--tasks: give SOURCE-TARGET pairs, e.g. 1-2,3-4");
  return out;
}

void addEval(CLI::App* task) {
  auto* c = task->add_subcommand("eval-robot", "the imitation experiment of section 5.5.2 (Table 5.2): six "
                                               "configurations of three objects, each reconfigured into the others");
  auto con = std::make_shared<RobotConnection>();
  auto json_out = std::make_shared<bool>(false);
  auto tasks = std::make_shared<std::string>();
  auto max_replans = std::make_shared<int>(2);
  con->addOptions(c);
  c->add_option("--tasks", *tasks, "only these SOURCE-TARGET pairs (1-based), e.g. 1-2,5-3; default all 30");
  c->add_option("--max-replans", *max_replans, "re-plans allowed per task")->capture_default_str();
  c->add_flag("--json", *json_out, "print the result as JSON");
  c->callback([=] {
    if (*max_replans < 0 || *max_replans > 20) throw Error("--max-replans must be in [0, 20]");
    const int n = static_cast<int>(tr::imitationConfigurations().size());
    const auto pairs = tasks->empty() ? std::vector<std::pair<int, int>>{} : parsePairs(*tasks, n);
    con->check();
    con->open();
    tr::RunOptions opt;
    opt.max_replans = *max_replans;
    const auto t0 = std::chrono::steady_clock::now();
    const auto res = tr::runImitationExperiment(*con->client, *con->sim, opt, pairs, [](const tr::ExperimentTask& t) {
      std::cerr << "task " << t.source + 1 << " -> " << t.target + 1 << ": " << tr::outcomeName(t.result.outcome)
                << (t.result.replans ? " (" + std::to_string(t.result.replans) + " re-plans)" : "")
                << (t.result.reason.empty() ? "" : ": " + t.result.reason) << "\n";
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int total = static_cast<int>(res.tasks.size());
    std::vector<std::vector<std::string>> table(n, std::vector<std::string>(n, "-"));
    for (const auto& t : res.tasks) table[t.source][t.target] = tr::outcomeName(t.result.outcome);
    json::Object o;
    json::set(o, "tasks", json::number(total));
    json::set(o, "successes", json::number(res.successes));
    json::set(o, "success_rate", json::number(total ? static_cast<double>(res.successes) / total : 0.0));
    json::Object kinds;
    for (const auto& [k, v] : res.outcomes) json::set(kinds, k, json::number(v));
    json::set(o, "outcomes", json::object(kinds));
    json::set(o, "replans", json::number(res.replans));
    json::set(o, "sim_time_s", json::number(res.sim_time_s));
    json::set(o, "wall_time_s", json::number(wall));
    std::vector<json::Value> rows, runs;
    for (const auto& row : table) {
      std::vector<json::Value> r;
      for (const auto& s : row) r.push_back(json::string(s));
      rows.push_back(json::array(r));
    }
    json::set(o, "table", json::array(rows));
    for (const auto& t : res.tasks) {
      json::Object j = runJson(t.result, -1).struct_value();
      json::set(j, "source", json::number(t.source + 1));
      json::set(j, "target", json::number(t.target + 1));
      runs.push_back(json::object(j));
    }
    json::set(o, "runs", json::array(runs));
    std::ostringstream s;
    s << "source \\ target";
    for (int j = 0; j < n; ++j) s << "\t" << j + 1;
    s << "\n";
    for (int i = 0; i < n; ++i) {
      s << i + 1;
      for (int j = 0; j < n; ++j) s << "\t" << table[i][j];
      s << "\n";
    }
    for (const auto& t : res.tasks)
      if (!t.result.success)
        s << t.source + 1 << " -> " << t.target + 1 << " " << tr::outcomeName(t.result.outcome) << ": "
          << t.result.reason << "\n";
    s << res.successes << " of " << total << " tasks succeeded";
    for (const auto& [k, v] : res.outcomes) s << ", " << k << " " << v;
    s << "; " << res.replans << " re-plans; " << fmt("%.0f s", res.sim_time_s) << " of robot time";
    emit(*json_out, json::print(o), s.str());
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
