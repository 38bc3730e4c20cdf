// The imitation experiment of thesis section 5.5.2 (Table 5.2) in simulation: the three
// objects (box, block, tape) in six configurations (as fig. 5.11), each reconfigured into
// each of the other five, 30 tasks. The "demonstration" is the target configuration.
#pragma once
#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "host/task_robot/task_execution.h"
#include "host/task_robot/vision_run.h"
#include "proto/task_robot_report.pb.h"

namespace apprentice::task_robot {

/// Poses of box, block and tape (in that order, the objects of robotSceneSpec()).
struct Configuration {
  std::array<task::Pose2, 3> poses;
};

/// The six configurations, all inside the simulated arm's reach.
std::vector<Configuration> imitationConfigurations();

/// The planner scene of robotSceneSpec() with the objects at configuration `source` and
/// targets at configuration `target` (indices from 0).
task::Scene imitationScene(int source, int target);

/// One task of Table 5.2.
struct ExperimentTask {
  int source = 0;  ///< configuration index, from 0
  int target = 0;  ///< configuration index, from 0
  RunResult result;  ///< how the task went
};

/// All tasks of a run of the experiment.
struct ExperimentResult {
  std::vector<ExperimentTask> tasks;    ///< in the order run
  int successes = 0;                    ///< tasks that succeeded
  std::map<std::string, int> outcomes;  ///< outcome name -> count
  int replans = 0;                      ///< over all tasks
  double sim_time_s = 0.0;
};

/// Runs the tasks source -> target for every pair in `pairs` (all 30 ordered pairs of
/// distinct configurations when empty): loads the source configuration into the simulator,
/// runs the task, records the outcome. `progress` is called after each task.
ExperimentResult runImitationExperiment(link::LinkClient& link, link::SimClient& sim,
                                        const RunOptions& options,
                                        const std::vector<std::pair<int, int>>& pairs = {},
                                        const std::function<void(const ExperimentTask&)>& progress = {});

/// The settings of `apprentice task eval-robot`.
struct ImitationOptions {
  /// SOURCE-TARGET configuration pairs, from 1 (two different configurations each); empty:
  /// all 30 ordered pairs.
  std::vector<std::pair<int, int>> tasks;
  int max_replans = 2;  ///< re-plans allowed per task, in [0, 20]
  /// Vision: each task on a simulator of its own that refuses ground truth until the run is
  /// over (runVisionImitationEvaluation); ground truth: the simulator's poses.
  Perception perception = Perception::kVision;
  VisionSetupSources vision_sources;  ///< calibration and models from files, or made at the start
};

/// Pairs given as text, "1-2,5-3" (from 1), for ImitationOptions::tasks. Throws
/// apprentice::Error naming --tasks when the text is not such a list.
std::vector<std::pair<int, int>> parseTaskPairs(const std::string& text);

/// Throws apprentice::Error naming the option (as the command line spells it) when one is
/// out of range; runImitationEvaluation() calls it too, callers may check before they start
/// a simulator.
void validateImitationOptions(const ImitationOptions& options);

/// Runs the experiment (runImitationExperiment) with ground truth on the robot behind link
/// and sim and returns its report: Table 5.2's outcomes per source and target, the counts and
/// every task's run. Throws apprentice::Error when options.perception is not ground truth.
ImitationReport runImitationEvaluation(link::LinkClient& link, link::SimClient& sim,
                                       const ImitationOptions& options,
                                       const std::function<void(const ExperimentTask&)>& progress = {});

/// Runs the experiment with the robot's own eyes: a first simulator (started with
/// `simulator`, which should refuse ground truth) calibrates the scene camera on the cleared
/// table and teaches box, block and tape standing at configuration 1 (or the files of
/// options.vision_sources are used); then every task runs on a fresh simulator started with
/// `simulator`, observed by the camera alone, and is scored with the ground truth revealed
/// after it (runTaskWithVision). The report is that of runImitationEvaluation, with
/// perception "vision"; `successes` and the outcomes are the scored ones.
ImitationReport runVisionImitationEvaluation(const robot::SimProcessOptions& simulator,
                                             const ImitationOptions& options,
                                             const std::function<void(const ExperimentTask&)>& progress = {});

}  // namespace apprentice::task_robot
