// Executing a task on the simulated arm (thesis section 5.5.2): read where the objects are
// (the simulator's ground truth, until vision lands), plan with the task planner, carry out
// each pickUp / putDown through the firmware, then check the final configuration against the
// goal and re-plan from what is found when an object slipped or was moved (type F2 failures),
// a bounded number of times.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/robot/pick_place.h"
#include "host/task/planner.h"
#include "host/task/planning_problem.h"
#include "host/task_robot/scene_mapping.h"
#include "proto/task_robot_report.pb.h"

namespace apprentice::task_robot {

/// How a task run ends (the outcome kinds of Table 5.2, for the simulator).
enum class Outcome {
  kSuccess,         ///< S: every object with a target within tolerance
  kObjectNotFound,  ///< F1: an object is missing, or the gripper closed on nothing
  kGraspFailure,    ///< F2: final configuration still off the goal after the last re-plan
  kCollision,       ///< F3: executing disturbed other objects and re-planning did not recover
  kToppled,         ///< an object no longer stands upright (no top grasp applies)
  kNoPlan,          ///< the planner found no plan (reason in RunResult::reason)
  kRobotError,      ///< the firmware refused or failed a motion (reason given)
};
/// "S", "F1", "F2", "F3", "toppled", "no_plan", "robot_error".
const char* outcomeName(Outcome o);

struct RunOptions {
  robot::PickPlaceOptions motion;  ///< approach height, grasp depth, speed (0.25 m/s)
  task::SearchOptions search;
  GoalTolerance tolerance;
  int max_replans = 2;             ///< plans after the first one, at most
  double moved_threshold_m = 0.01; ///< another object displaced this far by a step = collision
  double max_tilt_deg = 20.0;      ///< beyond this an object counts as toppled
  bool home_first = true;          ///< move to the home posture before the first step
  /// Called after each plan has been executed (plan index from 0), before the check: tests
  /// use it to disturb the world as a slipping object or a person would.
  std::function<void(int plan_index)> after_execution;
};

/// One executed (or attempted) step.
struct ExecutedStep {
  int plan_index = 0;   ///< 0 = first plan, 1 = first re-plan, ...
  std::string text;     ///< "pickUp(box, loc_box_s, box_center)"
  std::string op, object, location, grasp;
  task::Pose2 location_pose;
  bool completed = false;
  std::vector<std::string> disturbed;  ///< other objects moved > moved_threshold_m by it
};

/// Final error of one object with a target.
struct ObjectResult {
  std::string name;
  double position_error_m = 0.0;
  double yaw_error_deg = 0.0;
  bool within_tolerance = false;
  task::Pose2 final_pose, target;
};

struct RunResult {
  bool success = false;
  Outcome outcome = Outcome::kSuccess;
  std::string reason;                  ///< for failures: what went wrong, naming the object
  int plans = 0;                       ///< plans made (1 + re-plans)
  int replans = 0;
  std::vector<ExecutedStep> steps;     ///< every step executed, over all plans
  std::vector<ObjectResult> objects;   ///< at the end
  std::vector<std::string> events;     ///< F2/F3 events seen (and re-planned from)
  double sim_time_s = 0.0;             ///< simulated (firmware) time of the run
};

/// Runs the task: `scene` gives object types, grasps, the workspace and the targets (objects
/// without one may be moved out of the way); the current poses are replaced by the
/// simulator's ground truth. `orders` are mustOccurBefore between targets (learned
/// constraints, advice). The objects must already stand in the simulator's world (see
/// simSceneFor). Throws apprentice::Error only for bad input (objects missing from the
/// simulator at the start, grasps the jaws cannot take); execution failures are reported
/// in the result.
RunResult runTask(link::LinkClient& link, link::SimClient& sim, task::Scene scene,
                  const std::vector<task::ObjectOrder>& orders, const RunOptions& options = {});

/// Throws apprentice::Error naming --max-replans unless max_replans is in [0, 20].
void checkMaxReplans(int max_replans);

/// A run as `apprentice task run` prints it (proto/task_robot_report.proto), without the
/// wall time (the caller sets it when it timed the run alone).
TaskRunReport runReport(const RunResult& result);

}  // namespace apprentice::task_robot
