// Planner benchmark problems: n cubes in a narrow workspace whose targets are a seeded
// permutation of their sources, so every cycle of the permutation needs a temporary free
// location. The shortest plan length is known in closed form.
#pragma once
#include <cstdint>
#include <vector>

#include "host/task/scene.h"
#include "proto/task_report.pb.h"

namespace apprentice::task {

/// n cubes (4 cm) in two rows 10 cm apart, 6 cm apart within a row (so grasps closing along
/// the row hit the neighbours), targets a permutation of the slots drawn with mt19937(seed);
/// the table rectangle leaves one 8 cm strip for free locations.
Scene narrowWorkspaceScene(int objects, uint32_t seed);

/// Shortest plan length for narrowWorkspaceScene(objects, seed): 2 per displaced cube plus
/// 2 per permutation cycle longer than one (one detour through a free location each).
int narrowWorkspaceOptimalLength(int objects, uint32_t seed);

/// One row of `apprentice bench planner`: plans narrowWorkspaceScene(n, seed) with the
/// default (auto) search and with breadth-first search limited to baseline_max_states stored
/// states (at most 2^32 - 1), each `repetitions` times; the figures are those of the
/// median-time run (searches are deterministic, only times vary).
PlannerBenchRowReport benchPlanner(int objects, uint32_t seed, int64_t baseline_max_states,
                             int repetitions = 3);

/// The settings of `apprentice bench planner`; runPlannerBenchmark() checks them.
struct PlannerBenchOptions {
  uint32_t seed = 1;                         ///< seed of the target permutations
  int64_t baseline_max_states = 2'000'000;   ///< stored states before the baseline gives up, in [1, 2^32 - 1]
  int repetitions = 3;                       ///< runs per search, in [1, 100]; the median-time run is reported
};

/// benchPlanner for 3, 5, 10, 15 and 20 objects. Throws apprentice::Error naming the option
/// (as the command line spells it) when one is out of range.
PlannerBenchReport runPlannerBenchmark(const PlannerBenchOptions& options);

}  // namespace apprentice::task
