// From a scene, an optional learned task and human advice to a plan (sections 5.3.4, 5.5):
// targets from the task's goal states, mustOccurBefore from its constraints and the advice,
// checks that name why there is no plan, then the search.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "host/task/planner.h"
#include "host/task/task_model.h"

namespace apprentice::task {

/// Parses human advice (section 5.3.4): "X first" (X's target before every other object's
/// target) or "X before Y"; several clauses may be separated by ',' or ';'. Throws Error
/// naming the clause or the unknown object.
std::vector<ObjectOrder> parseAdvice(const Scene& scene, const std::string& advice);

/// Sets the scene's targets from the task's goal states (relative states resolved against
/// their reference object's target, world-frame offsets), and returns the task's constraints
/// between goal states as object orders. One goal state per object: the one ending the most
/// sequences (ties: lowest label). Throws Error for task objects missing from the scene or
/// cyclic references.
std::vector<ObjectOrder> applyTask(Scene& scene, const TaskModel& task);

/// The outcome of planning a task.
struct TaskPlan {
  std::unique_ptr<PlanningProblem> problem;  ///< the grounded problem (for PDDL, names)
  PlanResult result;                         ///< result.found, steps, statistics
  std::string reason;                        ///< why there is no plan, when !result.found
  bool searched = false;                     ///< false when a check refused before searching
  double grounding_time_ms = 0;              ///< predicates + free-space search, wall time
};

/// Grounds and plans. Before searching it refuses, with the reason, contradictory orders
/// (a cycle), unreachable targets or sources, and targets blocked for good (overlapping
/// targets); the search itself reports exhaustion.
TaskPlan planTask(const Scene& scene, const std::vector<ObjectOrder>& orders,
                  const SearchOptions& options);

/// Reads the steps of a plan in the form `task plan --json` prints ({"plan": [{"op",
/// "object", "location", "grasp"}, ...]}; other keys ignored) against problem's names.
/// Throws Error naming the step and the unknown op, object, location or grasp.
std::vector<PlanStep> planStepsFromJson(const PlanningProblem& problem,
                                        const google::protobuf::Struct& doc,
                                        const std::string& where);

}  // namespace apprentice::task
