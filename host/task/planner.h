// STRIPS-style search over packed world states (section 5.3): the operators pickUp(o, l, g)
// and putDown(o, l, g) with the thesis's preconditions and effects, an optimal A* search with
// an admissible heuristic, fast weighted/greedy variants, an uninformed breadth-first baseline,
// and a plan validator that replays a plan against the predicates.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "host/task/planning_problem.h"

namespace apprentice::task {

/// The two domain operations of Definition 1.
enum class Op { kPickUp, kPutDown };
const char* opName(Op op);  ///< "pickUp" / "putDown"

/// One grounded action: op(object, location, grasp).
struct PlanStep {
  Op op = Op::kPickUp;
  int object = -1;    ///< object index
  int location = -1;  ///< global location id
  int grasp = -1;     ///< grasp index within the object's type
};

/// How to search.
enum class SearchMethod {
  kBreadthFirst,   ///< uninformed, shortest plan (the baseline)
  kAStar,          ///< g + h with the admissible h: shortest plan
  kWeightedAStar,  ///< g + w h: fast, plan at most w times longer than shortest
  kGreedy,         ///< h only: fastest, no length bound
  kAuto,           ///< A* up to `optimal_up_to_objects` objects, weighted A* beyond
};
/// Parses "bfs", "astar", "weighted", "greedy", "auto"; throws Error otherwise.
SearchMethod parseSearchMethod(const std::string& name);
const char* searchMethodName(SearchMethod m);

struct SearchOptions {
  SearchMethod method = SearchMethod::kAuto;
  double weight = 2.0;              ///< w of weighted A*
  int optimal_up_to_objects = 6;    ///< kAuto uses A* up to this many objects
  int64_t max_states = 4'000'000;   ///< stored states before the search gives up
};

/// What a search found.
struct PlanResult {
  bool found = false;
  bool gave_up = false;            ///< hit max_states (no verdict on solvability)
  std::vector<PlanStep> steps;
  SearchMethod method = SearchMethod::kAStar;  ///< the method actually run
  int64_t expanded_states = 0;
  int64_t stored_states = 0;
  double search_time_ms = 0;       ///< wall time of the search alone
  std::string reason;              ///< why there is no plan, when !found
};

/// Searches for a plan from the initial state to: every object with a target at it, hand empty.
PlanResult plan(const PlanningProblem& problem, const SearchOptions& options);

/// The admissible heuristic of the A* search for the initial state (exposed for tests):
/// 2 per object away from its target, 1 if it is in the hand.
int initialHeuristic(const PlanningProblem& problem);

/// Result of replaying a plan.
struct Validation {
  bool valid = false;
  int failed_step = -1;  ///< index of the first step whose precondition fails, or steps.size()
                         ///< when the goal is not reached at the end
  std::string reason;
};
/// Replays `steps` from the initial state checking each precondition of section 5.3 against
/// the grounded predicates (an implementation independent of the search's packed states).
Validation validatePlan(const PlanningProblem& problem, const std::vector<PlanStep>& steps);

/// "pickUp(box, loc_box_s, box_center)".
std::string formatStep(const PlanningProblem& problem, const PlanStep& step);

}  // namespace apprentice::task
