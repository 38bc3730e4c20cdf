// `apprentice task learn|generalize|plan` and `apprentice bench planner` (thesis ch. 5).
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include <CLI/CLI.hpp>

#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "common/error.h"
#include "common/files.h"
#include "host/common/report_values.h"
#include "host/task/bench.h"
#include "host/task/pddl.h"
#include "host/task/task_planning.h"
#include "proto/task.pb.h"
#include "proto/task_report.pb.h"

namespace apprentice::cli {
namespace {

using namespace apprentice::task;

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

void learn(const std::string& path, bool as_json, const std::string& out, double min_dist_m) {
  DemonstrationSet spec;
  readJsonFile(path, spec);
  StateGenerationOptions opt;
  opt.min_cluster_distance_m = min_dist_m;
  const TaskModel task = learnTask(demonstrationsFromSpec(spec, path), opt);
  const google::protobuf::Struct doc = taskToJson(task);
  if (!out.empty()) writeFileAtomic(out, reportJson(doc));
  printReport(doc, as_json, formatTask(task) + (out.empty() ? "" : "written to " + out + "\n"));
}

std::vector<std::vector<std::string>> pairRows(const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& [a, b] : pairs) rows.push_back({a, b});
  return rows;
}

void generalize(const std::string& path, bool as_json) {
  google::protobuf::Struct doc;
  readJsonStruct(path, doc);
  const Generalization g = generalizeTask(labelledSequencesFromJson(doc, path), true);
  GeneralizationReport o;
  *o.mutable_constraints() = report::stringRows(pairRows(g.constraints));
  *o.mutable_contradictions_removed() = report::stringRows(pairRows(g.contradictions));
  for (const auto& s : g.goal) o.add_goal(s);
  for (const auto& s : g.superseded) o.add_superseded(s);
  std::ostringstream t;
  t << "constraints (" << g.constraints.size() << "):";
  for (const auto& c : g.constraints) t << " " << c.first << "<" << c.second;
  t << "\ncontradictions removed (" << g.contradictions.size() << "):";
  for (const auto& c : g.contradictions) t << " " << c.first << "/" << c.second;
  t << "\ngoal:";
  for (const auto& s : g.goal) t << " " << s;
  t << "\n";
  printReport(o, as_json, t.str());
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
  PlanValidationReport o;
  o.set_valid(v.valid);
  o.set_length(static_cast<uint32_t>(steps.size()));
  if (!v.valid) {
    o.mutable_failed_step()->set_value(v.failed_step);
    o.mutable_reason()->set_value(v.reason);
    if (a.json) printReport(o, true, "");
    throw Error("plan invalid: " + v.reason);
  }
  printReport(o, a.json, "valid plan of " + std::to_string(steps.size()) + " steps\n");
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
  if (a.max_states < 1 || a.max_states > UINT32_MAX)
    throw Error("--max-states must be in [1, " + std::to_string(UINT32_MAX) + "]");
  opt.max_states = a.max_states;
  const TaskPlan tp = planTask(scene, orders, opt);
  const PlanningProblem& p = *tp.problem;

  if (!a.emit_pddl.empty()) {
    writeFileAtomic(a.emit_pddl + "/domain.pddl", pddlDomain());
    writeFileAtomic(a.emit_pddl + "/problem.pddl", pddlProblem(p, scene.name.empty() ? "apprentice" : scene.name));
    if (tp.result.found) writeFileAtomic(a.emit_pddl + "/plan.pddl", pddlPlan(p, tp.result.steps));
  }

  TaskPlanReport o;
  std::ostringstream text;
  for (int l : p.freeLocations()) {
    const Location& loc = p.locations()[l];
    LocationReport* f = o.add_free_locations();
    f->set_name(loc.name);
    f->set_x(loc.pose.x_m);
    f->set_y(loc.pose.y_m);
    f->set_theta_deg(radToDeg(loc.pose.theta_rad));
  }
  std::vector<std::vector<std::string>> cons;
  for (const MustOccurBefore& m : p.constraints())
    cons.push_back({scene.objects[m.object_before].name, p.locations()[m.location_before].name,
                    scene.objects[m.object_after].name, p.locations()[m.location_after].name});
  *o.mutable_must_occur_before() = report::stringRows(cons);
  if (tp.searched) o.mutable_search()->set_value(searchMethodName(tp.result.method));
  o.set_expanded_states(static_cast<uint32_t>(tp.result.expanded_states));
  o.set_search_time_ms(tp.result.search_time_ms);
  o.set_grounding_time_ms(tp.grounding_time_ms);
  if (!tp.result.found) {
    *o.mutable_none()->mutable_plan() = report::null();
    o.mutable_none()->set_reason(tp.reason);
    if (a.json) printReport(o, true, "");
    throw Error("no plan: " + tp.reason);
  }
  const Validation v = validatePlan(p, tp.result.steps);
  if (!v.valid) throw Error("internal: the plan found does not validate: " + v.reason);
  FoundPlan* found = o.mutable_found();
  for (const PlanStep& s : tp.result.steps) {
    const Location& loc = p.locations()[s.location];
    PlanStepReport* st = found->add_plan();
    st->set_op(opName(s.op));
    st->set_object(scene.objects[s.object].name);
    st->set_location(loc.name);
    st->set_grasp(p.graspName(s.object, s.grasp));
    st->set_x(loc.pose.x_m);
    st->set_y(loc.pose.y_m);
    st->set_theta_deg(radToDeg(loc.pose.theta_rad));
    text << formatStep(p, s) << "   @ (" << fixed(loc.pose.x_m, 3) << ", " << fixed(loc.pose.y_m, 3)
         << ", " << fixed(radToDeg(loc.pose.theta_rad), 1) << " deg)\n";
  }
  found->set_length(static_cast<uint32_t>(found->plan_size()));
  found->set_valid(true);
  text << "length " << found->plan_size() << ", " << searchMethodName(tp.result.method) << ", "
       << tp.result.expanded_states << " states expanded, " << fixed(tp.result.search_time_ms, 2)
       << " ms search, " << fixed(tp.grounding_time_ms, 2) << " ms grounding\n";
  printReport(o, a.json, text.str());
}

std::string benchText(const PlannerBenchReport& r) {
  std::ostringstream t;
  t << "objects  method    time_ms   length  optimal  expanded    ground_ms | bfs time_ms  bfs length  bfs expanded  speed-up\n";
  for (const auto& row : r.rows())
    t << std::left << std::setw(9) << row.objects() << std::setw(10) << row.method() << std::setw(10)
      << fixed(row.time_ms(), 2) << std::setw(8) << row.plan_length() << std::setw(9) << row.optimal_length()
      << std::setw(12) << row.expanded_states() << std::setw(10) << fixed(row.grounding_time_ms(), 2) << "| "
      << std::setw(13) << (row.has_baseline_time_ms() ? fixed(row.baseline_time_ms().value(), 2) : "gave up")
      << std::setw(12)
      << (row.has_baseline_plan_length() ? std::to_string(row.baseline_plan_length().value()) : "-")
      << std::setw(14) << row.baseline_expanded_states()
      << (row.has_speedup() ? fixed(row.speedup().value(), 1) + "x" : "-") << "\n";
  return t.str();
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
  static PlannerBenchOptions bench_options;
  bp->add_flag("--json", bench_json, "print JSON");
  bp->add_option("--seed", bench_options.seed, "seed of the target permutations");
  bp->add_option("--baseline-max-states", bench_options.baseline_max_states, "stored states before the baseline gives up");
  bp->add_option("--repetitions", bench_options.repetitions, "runs per search; the median-time run is reported");
  bp->callback([] {
    const PlannerBenchReport r = runPlannerBenchmark(bench_options);
    printReport(r, bench_json, benchText(r));
  });
});

}  // namespace
}  // namespace apprentice::cli
