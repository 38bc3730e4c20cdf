#include "host/task/bench.h"

#include <algorithm>
#include <chrono>
#include <random>

#include "common/error.h"
#include "host/task/planner.h"

namespace apprentice::task {

namespace {
constexpr double kPitchX_m = 0.06, kRowY_m = 0.05, kCube_m = 0.04;

std::vector<int> permutation(int n, uint32_t seed) {
  std::mt19937 rng(seed);  // mt19937's output sequence is fixed by the standard
  std::vector<int> p(n);
  for (int i = 0; i < n; ++i) p[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(p[i], p[rng() % static_cast<uint32_t>(i + 1)]);
  return p;
}

Pose2 slot(int k) { return Pose2{(k / 2) * kPitchX_m, (k % 2 == 0) ? -kRowY_m : kRowY_m, 0}; }

Grasp cubeGrasp(const std::string& name, double yaw_rad) {
  Grasp g;
  g.name = name;
  g.yaw_rad = yaw_rad;
  const Eigen::Vector2d axis(std::cos(yaw_rad), std::sin(yaw_rad));  // closing direction
  for (double side : {-1.0, 1.0}) {
    const Eigen::Vector2d f = side * 0.032 * axis;
    g.spheres.push_back({Eigen::Vector3d(f.x(), f.y(), 0.025), 0.012});  // fingers
  }
  g.spheres.push_back({Eigen::Vector3d(0, 0, 0.11), 0.04});  // hand, above the cube
  return g;
}
}  // namespace

Scene narrowWorkspaceScene(int objects, uint32_t seed) {
  if (objects < 1 || objects > 40) throw Error("bench: objects must be in [1, 40]");
  Scene s;
  s.name = "narrow" + std::to_string(objects);
  ObjectType cube;
  cube.name = "cube";
  cube.size_m = Eigen::Vector2d(kCube_m, kCube_m);
  cube.height_m = 0.05;
  cube.grasps = {cubeGrasp("cube_x", 0), cubeGrasp("cube_y", M_PI / 2)};
  s.types.push_back(cube);
  const std::vector<int> perm = permutation(objects, seed);
  for (int i = 0; i < objects; ++i) {
    SceneObject o;
    o.name = "c" + std::to_string(i);
    o.type = 0;
    o.pose = slot(i);
    o.target = slot(perm[i]);
    s.objects.push_back(o);
  }
  const int columns = (objects + 1) / 2;
  s.workspace.x_min_m = -0.03;
  s.workspace.x_max_m = (columns - 1) * kPitchX_m + 0.03 + 0.08;
  s.workspace.y_min_m = -0.09;
  s.workspace.y_max_m = 0.09;
  s.workspace.base_m = Eigen::Vector2d(s.workspace.x_max_m / 2, -0.6);
  s.workspace.reach_min_m = 0.2;
  s.workspace.reach_max_m = 3.0;
  s.workspace.wrist_yaw_limit_rad = M_PI;
  s.free_space.grid_m = 0.02;
  s.free_space.max_locations = 2;
  return s;
}

int narrowWorkspaceOptimalLength(int objects, uint32_t seed) {
  const std::vector<int> perm = permutation(objects, seed);
  std::vector<bool> seen(objects, false);
  int length = 0;
  for (int i = 0; i < objects; ++i) {
    if (seen[i]) continue;
    int len = 0;
    for (int j = i; !seen[j]; j = perm[j]) {
      seen[j] = true;
      ++len;
    }
    if (len > 1) length += 2 * len + 2;
  }
  return length;
}

namespace {
// Runs the search `repetitions` times; returns the run with the median search time.
PlanResult medianRun(const PlanningProblem& problem, const SearchOptions& options, int repetitions) {
  std::vector<PlanResult> runs;
  for (int k = 0; k < repetitions; ++k) runs.push_back(plan(problem, options));
  std::sort(runs.begin(), runs.end(), [](const PlanResult& a, const PlanResult& b) {
    return a.search_time_ms < b.search_time_ms;
  });
  return runs[runs.size() / 2];
}
}  // namespace

PlannerBenchRowReport benchPlanner(int objects, uint32_t seed, int64_t baseline_max_states,
                                   int repetitions) {
  if (repetitions < 1) throw Error("bench: repetitions must be at least 1");
  PlannerBenchRowReport row;
  row.set_objects(static_cast<uint32_t>(objects));
  const Scene scene = narrowWorkspaceScene(objects, seed);
  const auto t0 = std::chrono::steady_clock::now();
  const PlanningProblem problem(scene, {});
  row.set_grounding_time_ms(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  row.set_optimal_length(static_cast<uint32_t>(narrowWorkspaceOptimalLength(objects, seed)));
  const PlanResult r = medianRun(problem, SearchOptions{}, repetitions);
  if (!r.found) throw Error("bench: no plan for " + std::to_string(objects) + " objects: " + r.reason);
  row.set_time_ms(r.search_time_ms);
  row.set_plan_length(static_cast<uint32_t>(r.steps.size()));
  row.set_expanded_states(static_cast<uint32_t>(r.expanded_states));
  row.set_method(searchMethodName(r.method));
  SearchOptions bfs;
  bfs.method = SearchMethod::kBreadthFirst;
  bfs.max_states = baseline_max_states;
  const PlanResult b = medianRun(problem, bfs, repetitions);
  row.set_baseline_expanded_states(static_cast<uint32_t>(b.expanded_states));
  if (b.found) {
    row.mutable_baseline_time_ms()->set_value(b.search_time_ms);
    row.mutable_baseline_plan_length()->set_value(static_cast<int>(b.steps.size()));
    if (r.search_time_ms > 0) row.mutable_speedup()->set_value(b.search_time_ms / r.search_time_ms);
  }
  return row;
}

PlannerBenchReport runPlannerBenchmark(const PlannerBenchOptions& o) {
  if (o.baseline_max_states < 1 || o.baseline_max_states > UINT32_MAX)
    throw Error("--baseline-max-states must be in [1, " + std::to_string(UINT32_MAX) + "]");
  if (o.repetitions < 1 || o.repetitions > 100) throw Error("--repetitions must be in [1, 100]");
  PlannerBenchReport r;
  for (int n : {3, 5, 10, 15, 20}) *r.add_rows() = benchPlanner(n, o.seed, o.baseline_max_states, o.repetitions);
  r.set_seed(o.seed);
  r.set_baseline_max_states(static_cast<uint32_t>(o.baseline_max_states));
  r.set_repetitions(static_cast<uint32_t>(o.repetitions));
  return r;
}

}  // namespace apprentice::task
