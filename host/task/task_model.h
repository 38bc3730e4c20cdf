// A learned task model (sections 5.4.2 and 5.4.3): the generated states, every demonstration
// as a state sequence, the order constraints and the goal; and its JSON file form.
#pragma once
#include <string>
#include <vector>

#include <google/protobuf/struct.pb.h>

#include "host/task/state_generation.h"
#include "host/task/task_generalization.h"

namespace apprentice::task {

struct TaskModel {
  std::vector<GeneratedState> states;
  std::vector<std::vector<std::string>> sequences;
  std::vector<Constraint> constraints;
  std::vector<std::string> goal;
  std::vector<Constraint> contradictions;  ///< removed pairs (reported, not used)

  /// The state with this id; throws Error naming `what` when unknown.
  const GeneratedState& state(const std::string& id, const std::string& what) const;
};

/// State generation, then task generalization of the labelled sequences (pick-and-place).
TaskModel learnTask(const std::vector<DemonstrationRecord>& demos,
                    const StateGenerationOptions& options = {});

/// {"states": [{"id", "object", "position_relative_to", "orientation_relative_to", "x", "y",
/// "theta_deg", "samples"}], "sequences": [[id]], "constraints": [[before, after]],
/// "goal": [id]}; a `..._relative_to` is null for absolute. x, y in metres.
google::protobuf::Struct taskToJson(const TaskModel& task);
/// Parses the form above (extra keys ignored) and checks it: known ids, finite numbers,
/// constraints and goal naming states. `where` prefixes error messages.
TaskModel taskFromJson(const google::protobuf::Struct& doc, const std::string& where);

/// The task as text, as Tables 5.6 (states) and 5.7 (sequences) lay it out, then the
/// constraints ("A<B") and the goal.
std::string formatTask(const TaskModel& task);

/// Human advice (section 5.3.4) as constraints between the task's goal states: "X first"
/// (X's goal state before every other object's) or "X before Y", clauses separated by ',' or
/// ';'. Constraints the task already has are not repeated. Throws Error naming the clause
/// or an object without a goal state.
std::vector<Constraint> adviceConstraints(const TaskModel& task, const std::string& advice);

/// Reads {"sequences": [[{"state": "A", "object": "plate"}, ...], ...]}.
std::vector<std::vector<LabelledStep>> labelledSequencesFromJson(const google::protobuf::Struct& doc,
                                                                 const std::string& where);

}  // namespace apprentice::task
