// The teaching experiment of thesis section 5.5.4.2, end to end in simulation: the simulated
// person performs one task three times, from start configurations 1, 2 and 3 of the
// imitation experiment towards configuration 6, always putting the tape in place before the
// others (the hidden constraint) and the other two in varying order; the robot records each
// demonstration with its own sensors, learns the task from its observations (5.4), and
// executes it from a fourth start configuration. Ground truth is read only to score.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "host/grasp/recognizer.h"
#include "host/link/link_client.h"
#include "host/link/sim_client.h"
#include "host/task/task_model.h"
#include "host/task_robot/task_execution.h"
#include "host/teaching/demonstration_recording.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/table_object.h"
#include "proto/sim.pb.h"

namespace apprentice::teaching {

struct TeachingExperimentOptions {
  std::vector<int> demonstration_starts = {0, 1, 2};  ///< configurations (from 0) the person starts from
  int goal = 5;        ///< the configuration every demonstration ends in (from 0)
  int run_start = 3;   ///< where the robot starts its own execution (from 0)
  std::string first_object = "tape";  ///< the object the person always places first
  uint64_t first_seed = 1;  ///< demonstration i is performed by person first_seed + i
  RecordOptions record;
  task::StateGenerationOptions learning;
};

/// The person's script for one demonstration: `first_object` first, then the others in the
/// order given by `variant` (0: the scene's order, 1: reversed) where their targets are free
/// at that time, else the other order. Throws apprentice::Error when neither order is
/// possible without putting an object where another still stands.
std::vector<sim::DemonstrationMove> teachingMoves(int start, int goal, const std::string& first_object,
                                                  int variant);

/// The simulator's scene of a configuration of the task scene (task_robot::robotSceneSpec),
/// with the arm out of the scene camera's view.
sim::Scene teachingScene(int configuration);

/// How the robot's own execution is carried out: runs the task (targets set in `scene`,
/// `orders` its constraints) on the robot as it stands and returns the result.
using TaskExecutor =
    std::function<task_robot::RunResult(const task::Scene& scene, const std::vector<task::ObjectOrder>& orders)>;

/// One demonstration as observed, against the person's script.
struct ObservedDemonstration {
  int start = 0;
  std::vector<sim::DemonstrationMove> script;
  RecordedDemonstration recording;
  /// Largest error of an observed move against the script's move of the same index (m, deg);
  /// -1 when the counts differ.
  double max_position_error_m = -1, max_yaw_error_deg = -1;
  bool moves_match = false;  ///< same objects in the same order as the script
  /// The grasp types the person took, from their own account (for scoring recognition).
  std::vector<std::string> person_grasps;
};

struct TeachingExperimentResult {
  std::vector<ObservedDemonstration> demonstrations;
  task::TaskModel task;                 ///< learned from the observations
  bool first_object_first = false;      ///< the constraints put first_object's goal before the others'
  task_robot::RunResult run;
  /// After the run, from ground truth: the largest error of an object against configuration goal.
  double run_position_error_m = 0, run_yaw_error_deg = 0;
  bool run_success = false;             ///< the robot's run succeeded and the truth is within 1 cm, 5 deg
};

/// Runs the experiment. The simulator must refuse ground truth (the robot perceives); it is
/// revealed after the run, to score. `calibration` and `models` are the robot's (camera
/// calibrate, teach objects on the task scene's objects). Throws apprentice::Error when a
/// demonstration cannot be performed or recorded.
TeachingExperimentResult runTeachingExperiment(link::LinkClient& link, link::SimClient& sim,
                                               const vision::CalibratedCamera& calibration,
                                               const std::vector<vision::TableObject>& models,
                                               const grasp::GraspRecognizer& recognizer,
                                               const TaskExecutor& execute,
                                               const TeachingExperimentOptions& options = {},
                                               const std::function<void(const std::string&)>& progress = {});

}  // namespace apprentice::teaching
