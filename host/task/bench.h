// Planner benchmark problems: n cubes in a narrow workspace whose targets are a seeded
// permutation of their sources, so every cycle of the permutation needs a temporary free
// location. The shortest plan length is known in closed form.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "host/task/scene.h"

namespace apprentice::task {

/// n cubes (4 cm) in two rows 10 cm apart, 6 cm apart within a row (so grasps closing along
/// the row hit the neighbours), targets a permutation of the slots drawn with mt19937(seed);
/// the table rectangle leaves one 8 cm strip for free locations.
Scene narrowWorkspaceScene(int objects, uint32_t seed);

/// Shortest plan length for narrowWorkspaceScene(objects, seed): 2 per displaced cube plus
/// 2 per permutation cycle longer than one (one detour through a free location each).
int narrowWorkspaceOptimalLength(int objects, uint32_t seed);

/// One row of `apprentice bench planner`.
struct PlannerBenchRow {
  int objects = 0;
  double time_ms = 0;            ///< search wall time of the median run
  double grounding_time_ms = 0;  ///< predicates + free-space search, once
  int plan_length = 0;
  int optimal_length = 0;
  int64_t expanded_states = 0;
  const char* method = "";
  std::optional<double> baseline_time_ms;  ///< none: the baseline gave up
  std::optional<int> baseline_plan_length;
  int64_t baseline_expanded_states = 0;
};

/// Plans narrowWorkspaceScene(n, seed) with the default (auto) search and with breadth-first
/// search limited to baseline_max_states stored states, each `repetitions` times; the
/// figures are those of the median-time run (searches are deterministic, only times vary).
PlannerBenchRow benchPlanner(int objects, uint32_t seed, int64_t baseline_max_states,
                             int repetitions = 3);

}  // namespace apprentice::task
