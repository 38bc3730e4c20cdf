// Task generalization from several demonstrations (section 5.4.3): pairwise order
// constraints from every state sequence, contradicting pairs removed; for pick-and-place
// tasks only each object's final state is a goal and constraints on superseded states are
// dropped (section 5.5.4.2).
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace apprentice::task {

/// One step of a labelled state sequence: the state reached and the object it moves.
struct LabelledStep {
  std::string state;   ///< state label, e.g. "C"
  std::string object;  ///< object the state is about, e.g. "tape"
};

/// "before must occur before after".
using Constraint = std::pair<std::string, std::string>;

struct Generalization {
  std::vector<Constraint> constraints;     ///< kept, sorted by label order
  std::vector<Constraint> contradictions;  ///< pairs seen in both orders (each once, a < b)
  std::vector<std::string> goal;           ///< goal states, label order
  std::vector<std::string> superseded;     ///< states dropped as not final (pick-and-place)
};

/// Orders labels "A" < "B" < ... < "Z" < "AA": shorter first, then lexicographic.
bool labelLess(const std::string& a, const std::string& b);

/// Builds the task model's constraints and goal. With pick_and_place, the goal is the set of
/// states that end their object's moves in at least one sequence and every constraint
/// naming another state is dropped; otherwise every state is a goal. Throws Error on empty
/// input, empty labels, or a state label used for two objects.
Generalization generalizeTask(const std::vector<std::vector<LabelledStep>>& sequences,
                              bool pick_and_place = true);

}  // namespace apprentice::task
