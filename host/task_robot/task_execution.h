// Executing a task on the simulated arm (thesis section 5.5.2): observe where the objects are
// (the scene camera, or the simulator's ground truth for comparison: world_observer.h), plan
// with the task planner, carry out each pickUp / putDown through the firmware, look again
// after each put-down, and re-plan from what is seen when an object slipped or was moved (F2)
// or another object was displaced (F3), a bounded number of times; the robot "visually
// verifies the final configuration ... and re-plans" (5.5.2).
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
#include "host/task_robot/world_observer.h"
#include "proto/task_robot_report.pb.h"

namespace apprentice::task_robot {

/// How a task run ends (the outcome kinds of Table 5.2, for the simulator).
enum class Outcome {
  kSuccess,         ///< S: every object with a target within tolerance
  kObjectNotFound,  ///< F1: an object is not found (by the camera), or the gripper closed on nothing
  kGraspFailure,    ///< F2: final configuration still off the goal after the last re-plan
  kCollision,       ///< F3: executing disturbed other objects and re-planning did not recover; or
                    ///< the robot saw success where ground truth, scoring after the run, does
                    ///< not (imprecise pose estimation, as the thesis's F3)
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
  /// Where object poses come from; nullptr: the simulator's ground truth (GroundTruthObserver
  /// on the sim client given to runTask). Must outlive the run.
  WorldObserver* observer = nullptr;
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
  /// The run's outcome: what the robot decided from its observations, or, after
  /// scoreWithGroundTruth, the scored outcome (a perceived success that ground truth puts
  /// outside tolerance becomes F3).
  bool success = false;
  Outcome outcome = Outcome::kSuccess;
  std::string reason;                  ///< for failures: what went wrong, naming the object
  std::string perception = "ground-truth";  ///< the observer's name
  bool perceived_success = false;      ///< the robot's own decision, from what it observed
  /// Objects with a target as the robot last observed them (with ground truth, = objects).
  std::vector<ObjectResult> perceived_objects;
  int plans = 0;                       ///< plans made (1 + re-plans)
  int replans = 0;
  std::vector<ExecutedStep> steps;     ///< every step executed, over all plans
  /// Objects with a target at the end: as observed, or as scored by ground truth after the
  /// run (scoreWithGroundTruth).
  std::vector<ObjectResult> objects;
  std::vector<std::string> events;     ///< F2/F3 events seen (and re-planned from)
  double sim_time_s = 0.0;             ///< simulated (firmware) time of the run
};

/// Runs the task: `scene` gives object types, grasps, the workspace and the targets (objects
/// without one may be moved out of the way); the current poses are replaced by what the
/// observer (RunOptions::observer; default the simulator's ground truth through `sim`) reports.
/// `orders` are mustOccurBefore between targets (learned constraints, advice). The objects
/// must already stand in the simulator's world (see simSceneFor). Throws apprentice::Error
/// only for bad input (objects the observer can never see, grasps the jaws cannot take);
/// execution failures, an object the camera does not find among them (F1), are reported in
/// the result. With vision, `sim` is not used: the run reads no ground truth.
RunResult runTask(link::LinkClient& link, link::SimClient& sim, task::Scene scene,
                  const std::vector<task::ObjectOrder>& orders, const RunOptions& options = {});

/// Scores a finished run against the simulator's poses read after it (ground truth revealed):
/// sets `objects` to the true final errors and, when the robot saw success but an object is
/// truly outside tolerance, makes the outcome F3 (imprecise pose estimation), naming the
/// object. When an object of the scene is not in `poses` at all, nothing is scored: the run
/// fails (F1 if the robot saw success) and the reason names it.
void scoreWithGroundTruth(RunResult& result, const task::Scene& scene, const std::vector<sim::ObjectPose>& poses,
                          const GoalTolerance& tolerance = {});

/// Throws apprentice::Error naming --max-replans unless max_replans is in [0, 20].
void checkMaxReplans(int max_replans);

/// A run as `apprentice task run` prints it (proto/task_robot_report.proto), without the
/// wall time (the caller sets it when it timed the run alone).
TaskRunReport runReport(const RunResult& result);

}  // namespace apprentice::task_robot
