// `apprentice task learn|generalize|plan` and `apprentice bench planner` (thesis ch. 5).
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include <CLI/CLI.hpp>

#include "host/cli/registry.h"
#include "common/error.h"
#include "common/files.h"
#include "host/common/json_out.h"
#include "host/task/bench.h"
#include "host/task/pddl.h"
#include "host/task/task_planning.h"
#include "proto/task.pb.h"

namespace apprentice::cli {
namespace {

using namespace apprentice::task;

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string taskText(const TaskModel& t) {
  std::ostringstream s;
  s << "State  Object   Rel.pos   Rel.ori   x [m]     y [m]     theta [deg]  samples\n";
  for (const GeneratedState& st : t.states)
    s << std::left << std::setw(7) << st.id << std::setw(9) << st.object << std::setw(10)
      << st.position_relative_to.value_or("-") << std::setw(10)
      << st.orientation_relative_to.value_or("-") << std::setw(10) << fixed(st.x_m, 4)
      << std::setw(10) << fixed(st.y_m, 4) << std::setw(13) << fixed(st.theta_deg, 1)
      << st.samples << "\n";
  for (size_t q = 0; q < t.sequences.size(); ++q) {
    s << "sequence " << q + 1 << ": ";
    for (size_t k = 0; k < t.sequences[q].size(); ++k) s << (k ? "-" : "") << t.sequences[q][k];
    s << "\n";
  }
  s << "constraints (" << t.constraints.size() << "):";
  for (const auto& c : t.constraints) s << " " << c.first << "<" << c.second;
  s << "\ngoal:";
  for (const auto& g : t.goal) s << " " << g;
  s << "\n";
  return s.str();
}

void learn(const std::string& path, bool as_json, const std::string& out, double min_dist_m) {
  DemonstrationSet spec;
  readJsonFile(path, spec);
  StateGenerationOptions opt;
  opt.min_cluster_distance_m = min_dist_m;
  const TaskModel task = learnTask(demonstrationsFromSpec(spec, path), opt);
  const google::protobuf::Struct doc = taskToJson(task);
  if (!out.empty()) writeFileAtomic(out, json::print(doc));
  emit(as_json, json::print(doc), taskText(task) + (out.empty() ? "" : "written to " + out + "\n"));
}

void generalize(const std::string& path, bool as_json) {
  google::protobuf::Struct doc;
  readJsonStruct(path, doc);
  const Generalization g = generalizeTask(labelledSequencesFromJson(doc, path), true);
  json::Object o;
  std::vector<json::Value> cons, contra, goal, sup;
  for (const auto& c : g.constraints)
    cons.push_back(json::array({json::string(c.first), json::string(c.second)}));
  for (const auto& c : g.contradictions)
    contra.push_back(json::array({json::string(c.first), json::string(c.second)}));
  for (const auto& s : g.goal) goal.push_back(json::string(s));
  for (const auto& s : g.superseded) sup.push_back(json::string(s));
  json::set(o, "constraints", json::array(cons));
  json::set(o, "contradictions_removed", json::array(contra));
  json::set(o, "goal", json::array(goal));
  json::set(o, "superseded", json::array(sup));
  std::ostringstream t;
  t << "constraints (" << g.constraints.size() << "):";
  for (const auto& c : g.constraints) t << " " << c.first << "<" << c.second;
  t << "\ncontradictions removed (" << g.contradictions.size() << "):";
  for (const auto& c : g.contradictions) t << " " << c.first << "/" << c.second;
  t << "\ngoal:";
  for (const auto& s : g.goal) t << " " << s;
  t << "\n";
  emit(as_json, json::print(o), t.str());
}

struct PlanArgs {
  std::string scene, task, emit_pddl, search = "auto";
  std::vector<std::string> advice;
  double weight = 2.0;
  int64_t max_states = 4'000'000;
  bool json = false;
};

// The scene with targets from --task, and the orders from --task and --advice.
std::vector<ObjectOrder> buildOrders(const PlanArgs& a, Scene& scene) {
  std::vector<ObjectOrder> orders;
  if (!a.task.empty()) {
    google::protobuf::Struct doc;
    readJsonStruct(a.task, doc);
    const auto task_orders = applyTask(scene, taskFromJson(doc, a.task));
    orders.insert(orders.end(), task_orders.begin(), task_orders.end());
  }
  for (const std::string& adv : a.advice) {
    const auto adv_orders = parseAdvice(scene, adv);
    orders.insert(orders.end(), adv_orders.begin(), adv_orders.end());
  }
  return orders;
}

void validateCommand(const PlanArgs& a, const std::string& plan_path) {
  Scene scene = loadScene(a.scene);
  const std::vector<ObjectOrder> orders = buildOrders(a, scene);
  const PlanningProblem p(scene, orders);
  google::protobuf::Struct doc;
  readJsonStruct(plan_path, doc);
  const std::vector<PlanStep> steps = planStepsFromJson(p, doc, plan_path);
  const Validation v = validatePlan(p, steps);
  json::Object o;
  json::set(o, "valid", json::boolean(v.valid));
  json::set(o, "length", json::number(static_cast<double>(steps.size())));
  json::set(o, "failed_step", v.valid ? json::null() : json::number(v.failed_step));
  json::set(o, "reason", v.valid ? json::null() : json::string(v.reason));
  if (!v.valid) {
    if (a.json) emit(true, json::print(o), "");
    throw Error("plan invalid: " + v.reason);
  }
  emit(a.json, json::print(o), "valid plan of " + std::to_string(steps.size()) + " steps\n");
}

void planCommand(const PlanArgs& a) {
  Scene scene = loadScene(a.scene);
  const std::vector<ObjectOrder> orders = buildOrders(a, scene);
  bool any_target = false;
  for (const auto& o : scene.objects) any_target = any_target || o.target.has_value();
  if (!any_target) throw Error(a.scene + ": no object has a target (give targets or --task)");
  SearchOptions opt;
  opt.method = parseSearchMethod(a.search);
  opt.weight = a.weight;
  if (!(a.weight >= 1.0) || !std::isfinite(a.weight)) throw Error("--weight must be >= 1");
  if (a.max_states < 1) throw Error("--max-states must be positive");
  opt.max_states = a.max_states;
  const TaskPlan tp = planTask(scene, orders, opt);
  const PlanningProblem& p = *tp.problem;

  if (!a.emit_pddl.empty()) {
    writeFileAtomic(a.emit_pddl + "/domain.pddl", pddlDomain());
    writeFileAtomic(a.emit_pddl + "/problem.pddl", pddlProblem(p, scene.name.empty() ? "apprentice" : scene.name));
    if (tp.result.found) writeFileAtomic(a.emit_pddl + "/plan.pddl", pddlPlan(p, tp.result.steps));
  }

  json::Object o;
  std::ostringstream text;
  std::vector<json::Value> frees;
  for (int l : p.freeLocations()) {
    json::Object f;
    const Location& loc = p.locations()[l];
    json::set(f, "name", json::string(loc.name));
    json::set(f, "x", json::number(loc.pose.x_m));
    json::set(f, "y", json::number(loc.pose.y_m));
    json::set(f, "theta_deg", json::number(radToDeg(loc.pose.theta_rad)));
    frees.push_back(json::object(f));
  }
  json::set(o, "free_locations", json::array(frees));
  std::vector<json::Value> cons;
  for (const MustOccurBefore& m : p.constraints())
    cons.push_back(json::array({json::string(scene.objects[m.object_before].name),
                                json::string(p.locations()[m.location_before].name),
                                json::string(scene.objects[m.object_after].name),
                                json::string(p.locations()[m.location_after].name)}));
  json::set(o, "must_occur_before", json::array(cons));
  json::set(o, "search", tp.searched ? json::string(searchMethodName(tp.result.method)) : json::null());
  json::set(o, "expanded_states", json::number(static_cast<double>(tp.result.expanded_states)));
  json::set(o, "search_time_ms", json::number(tp.result.search_time_ms));
  json::set(o, "grounding_time_ms", json::number(tp.grounding_time_ms));
  if (!tp.result.found) {
    json::set(o, "plan", json::null());
    json::set(o, "length", json::null());
    json::set(o, "reason", json::string(tp.reason));
    if (a.json) emit(true, json::print(o), "");
    throw Error("no plan: " + tp.reason);
  }
  const Validation v = validatePlan(p, tp.result.steps);
  if (!v.valid) throw Error("internal: the plan found does not validate: " + v.reason);
  std::vector<json::Value> steps;
  for (const PlanStep& s : tp.result.steps) {
    json::Object st;
    const Location& loc = p.locations()[s.location];
    json::set(st, "op", json::string(opName(s.op)));
    json::set(st, "object", json::string(scene.objects[s.object].name));
    json::set(st, "location", json::string(loc.name));
    json::set(st, "grasp", json::string(p.graspName(s.object, s.grasp)));
    json::set(st, "x", json::number(loc.pose.x_m));
    json::set(st, "y", json::number(loc.pose.y_m));
    json::set(st, "theta_deg", json::number(radToDeg(loc.pose.theta_rad)));
    steps.push_back(json::object(st));
    text << formatStep(p, s) << "   @ (" << fixed(loc.pose.x_m, 3) << ", " << fixed(loc.pose.y_m, 3)
         << ", " << fixed(radToDeg(loc.pose.theta_rad), 1) << " deg)\n";
  }
  json::set(o, "plan", json::array(steps));
  json::set(o, "length", json::number(static_cast<double>(steps.size())));
  json::set(o, "valid", json::boolean(true));
  text << "length " << steps.size() << ", " << searchMethodName(tp.result.method) << ", "
       << tp.result.expanded_states << " states expanded, " << fixed(tp.result.search_time_ms, 2)
       << " ms search, " << fixed(tp.grounding_time_ms, 2) << " ms grounding\n";
  emit(a.json, json::print(o), text.str());
}

void benchPlannerCommand(bool as_json, uint32_t seed, int64_t baseline_max_states, int reps) {
  std::vector<json::Value> rows;
  std::ostringstream t;
  t << "objects  method    time_ms   length  optimal  expanded    ground_ms | bfs time_ms  bfs length  bfs expanded  speed-up\n";
  for (int n : {3, 5, 10, 15, 20}) {
    const PlannerBenchRow r = benchPlanner(n, seed, baseline_max_states, reps);
    json::Object o;
    json::set(o, "objects", json::number(n));
    json::set(o, "method", json::string(r.method));
    json::set(o, "time_ms", json::number(r.time_ms));
    json::set(o, "grounding_time_ms", json::number(r.grounding_time_ms));
    json::set(o, "plan_length", json::number(r.plan_length));
    json::set(o, "optimal_length", json::number(r.optimal_length));
    json::set(o, "expanded_states", json::number(static_cast<double>(r.expanded_states)));
    json::set(o, "baseline_time_ms", r.baseline_time_ms ? json::number(*r.baseline_time_ms) : json::null());
    json::set(o, "baseline_plan_length",
              r.baseline_plan_length ? json::number(*r.baseline_plan_length) : json::null());
    json::set(o, "baseline_expanded_states", json::number(static_cast<double>(r.baseline_expanded_states)));
    json::set(o, "speedup", r.baseline_time_ms && r.time_ms > 0
                                ? json::number(*r.baseline_time_ms / r.time_ms) : json::null());
    rows.push_back(json::object(o));
    t << std::left << std::setw(9) << n << std::setw(10) << r.method << std::setw(10)
      << fixed(r.time_ms, 2) << std::setw(8) << r.plan_length << std::setw(9) << r.optimal_length
      << std::setw(12) << r.expanded_states << std::setw(10) << fixed(r.grounding_time_ms, 2)
      << "| " << std::setw(13)
      << (r.baseline_time_ms ? fixed(*r.baseline_time_ms, 2) : "gave up") << std::setw(12)
      << (r.baseline_plan_length ? std::to_string(*r.baseline_plan_length) : "-") << std::setw(14)
      << r.baseline_expanded_states
      << (r.baseline_time_ms && r.time_ms > 0 ? fixed(*r.baseline_time_ms / r.time_ms, 1) + "x" : "-")
      << "\n";
  }
  json::Object doc;
  json::set(doc, "rows", json::array(rows));
  json::set(doc, "seed", json::number(seed));
  json::set(doc, "baseline_max_states", json::number(static_cast<double>(baseline_max_states)));
  json::set(doc, "repetitions", json::number(reps));
  emit(as_json, json::print(doc), t.str());
}

static CommandRegistrar reg([](CLI::App& root) {
  CLI::App* task = subcommandGroup(root, "task", "task-level learning and planning (thesis ch. 5)");

  auto* learn_cmd = task->add_subcommand("learn", "states, sequences, constraints and goal from demonstrations (5.4)");
  static std::string demos_path, out_path;
  static bool learn_json = false;
  static double min_dist_m = 0.10;
  learn_cmd->add_option("DEMOS", demos_path, "demonstrations JSON file")->required();
  learn_cmd->add_flag("--json", learn_json, "print the task model as JSON");
  learn_cmd->add_option("--out", out_path, "write the task model (JSON) to this file");
  learn_cmd->add_option("--min-cluster-distance", min_dist_m,
                        "minimum distance between placements of one object that count as different states [m]");
  learn_cmd->callback([] {
    if (!(min_dist_m > 0) || !std::isfinite(min_dist_m)) throw Error("--min-cluster-distance must be positive");
    learn(demos_path, learn_json, out_path, min_dist_m);
  });

  auto* gen_cmd = task->add_subcommand("generalize", "constraints and goal from labelled state sequences (5.4.3)");
  static std::string seqs_path;
  static bool gen_json = false;
  gen_cmd->add_option("SEQS", seqs_path, "labelled sequences JSON file")->required();
  gen_cmd->add_flag("--json", gen_json, "print JSON");
  gen_cmd->callback([] { generalize(seqs_path, gen_json); });

  auto* plan_cmd = task->add_subcommand("plan", "plan pickUp/putDown steps for a scene (5.3)");
  static PlanArgs pa;
  plan_cmd->add_option("--scene", pa.scene, "scene JSON file")->required();
  plan_cmd->add_option("--task", pa.task, "task model JSON from `task learn` (targets and constraints)");
  plan_cmd->add_option("--advice", pa.advice, "human advice: \"X first\" or \"X before Y\" (repeatable)");
  plan_cmd->add_flag("--json", pa.json, "print JSON");
  plan_cmd->add_option("--emit-pddl", pa.emit_pddl, "write domain.pddl, problem.pddl (and plan.pddl) to this folder");
  plan_cmd->add_option("--search", pa.search, "auto (A* up to 6 objects, else weighted), astar, weighted, greedy, bfs");
  plan_cmd->add_option("--weight", pa.weight, "w of weighted A* (>= 1)");
  plan_cmd->add_option("--max-states", pa.max_states, "give up after storing this many states");
  plan_cmd->callback([] { planCommand(pa); });

  auto* val_cmd = task->add_subcommand("validate", "replay a plan against the predicates of a scene");
  static PlanArgs va;
  static std::string plan_path;
  val_cmd->add_option("PLAN", plan_path, "plan JSON ({\"plan\": [{\"op\", \"object\", \"location\", \"grasp\"}]})")->required();
  val_cmd->add_option("--scene", va.scene, "scene JSON file")->required();
  val_cmd->add_option("--task", va.task, "task model JSON (targets and constraints)");
  val_cmd->add_option("--advice", va.advice, "human advice (repeatable)");
  val_cmd->add_flag("--json", va.json, "print JSON");
  val_cmd->callback([] { validateCommand(va, plan_path); });

  CLI::App* bench = subcommandGroup(root, "bench", "benchmarks and system evaluations");
  auto* bp = bench->add_subcommand("planner", "planner vs breadth-first baseline, 3-20 objects, narrow workspace");
  static bool bench_json = false;
  static uint32_t bench_seed = 1;
  static int64_t bench_max = 2'000'000;
  static int bench_reps = 3;
  bp->add_flag("--json", bench_json, "print JSON");
  bp->add_option("--seed", bench_seed, "seed of the target permutations");
  bp->add_option("--baseline-max-states", bench_max, "stored states before the baseline gives up");
  bp->add_option("--repetitions", bench_reps, "runs per search; the median-time run is reported");
  bp->callback([] {
    if (bench_max < 1) throw Error("--baseline-max-states must be positive");
    if (bench_reps < 1 || bench_reps > 100) throw Error("--repetitions must be in [1, 100]");
    benchPlannerCommand(bench_json, bench_seed, bench_max, bench_reps);
  });
});

}  // namespace
}  // namespace apprentice::cli
