#include "host/teaching/teaching_experiment.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "host/robot/camera_setup.h"
#include "host/robot/pick_place.h"
#include "host/robot/vision_setup.h"
#include "host/task/geometry.h"
#include "host/task/task_planning.h"
#include "host/task_robot/imitation_experiment.h"
#include "host/task_robot/scene_mapping.h"
#include "proto/task.pb.h"

namespace apprentice::teaching {

namespace {

constexpr double kFootprintMargin_m = 0.005;  // the person leaves this much room around objects

task::Scene taskScene() { return task::sceneFromSpec(task_robot::robotSceneSpec(), "robot scene"); }

// True when putting object k at target leaves it clear of every other object where it stands.
bool clear(const task::Scene& scene, const std::vector<task::Pose2>& now, size_t k, const task::Pose2& target) {
  const Eigen::Vector2d margin(2 * kFootprintMargin_m, 2 * kFootprintMargin_m);
  for (size_t j = 0; j < now.size(); ++j)
    if (j != k && task::footprintsOverlap(target, scene.typeOf(int(k)).size_m + margin, now[j],
                                          scene.typeOf(int(j)).size_m + margin))
      return false;
  return true;
}

}  // namespace

std::vector<sim::DemonstrationMove> teachingMoves(int start, int goal, const std::string& first_object, int variant) {
  const auto configs = task_robot::imitationConfigurations();
  const int n = int(configs.size());
  if (start < 0 || start >= n || goal < 0 || goal >= n || start == goal)
    throw Error("teaching: start and goal must be two different configurations (1 to " + std::to_string(n) + ")");
  const task::Scene scene = taskScene();
  const int first = scene.objectIndex(first_object, "teaching: the first object");
  std::vector<int> rest;
  for (int i = 0; i < int(scene.objects.size()); ++i)
    if (i != first) rest.push_back(i);
  if (variant % 2) std::reverse(rest.begin(), rest.end());
  std::vector<std::vector<int>> orders;
  for (int v = 0; v < 2; ++v) {
    std::vector<int> o = {first};
    o.insert(o.end(), rest.begin(), rest.end());
    orders.push_back(o);
    std::reverse(rest.begin(), rest.end());
  }
  for (const auto& order : orders) {
    std::vector<task::Pose2> now(configs[size_t(start)].poses.begin(), configs[size_t(start)].poses.end());
    bool ok = true;
    for (int k : order) {
      const task::Pose2& target = configs[size_t(goal)].poses.at(size_t(k));
      if (!clear(scene, now, size_t(k), target)) {
        ok = false;
        break;
      }
      now[size_t(k)] = target;
    }
    if (!ok) continue;
    std::vector<sim::DemonstrationMove> moves;
    for (int k : order) {
      const task::Pose2& t = configs[size_t(goal)].poses.at(size_t(k));
      sim::DemonstrationMove m;
      m.set_object(scene.objects[size_t(k)].name);
      m.set_x(t.x_m);
      m.set_y(t.y_m);
      m.set_theta_deg(task::radToDeg(t.theta_rad));
      moves.push_back(m);
    }
    return moves;
  }
  throw Error("teaching: from configuration " + std::to_string(start + 1) + " to " + std::to_string(goal + 1) +
              " with " + first_object + " first, every order puts an object where another still stands");
}

sim::Scene teachingScene(int configuration) {
  return robot::withArmOutOfView(task_robot::simSceneFor(task_robot::imitationScene(configuration, configuration)));
}

TeachingExperimentResult runTeachingExperiment(link::LinkClient& link, link::SimClient& sim,
                                               const vision::CalibratedCamera& calibration,
                                               const std::vector<vision::TableObject>& models,
                                               const grasp::GraspRecognizer& recognizer,
                                               const TaskExecutor& execute, const TeachingExperimentOptions& o,
                                               const std::function<void(const std::string&)>& progress) {
  const auto configs = task_robot::imitationConfigurations();
  const int n = int(configs.size());
  if (o.demonstration_starts.empty()) throw Error("teaching experiment: no demonstrations");
  for (int s : o.demonstration_starts)
    if (s < 0 || s >= n || s == o.goal) throw Error("teaching experiment: bad start configuration");
  if (o.run_start < 0 || o.run_start >= n || o.run_start == o.goal)
    throw Error("teaching experiment: bad start configuration for the run");
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };

  TeachingExperimentResult res;
  task::DemonstrationSet observed;
  for (size_t i = 0; i < o.demonstration_starts.size(); ++i) {
    ObservedDemonstration d;
    d.start = o.demonstration_starts[i];
    d.script = teachingMoves(d.start, o.goal, o.first_object, int(i));
    say("demonstration " + std::to_string(i + 1) + ": configuration " + std::to_string(d.start + 1) + " -> " +
        std::to_string(o.goal + 1));
    sim.loadScene(teachingScene(d.start));
    RecordOptions ro = o.record;
    ro.seed = o.first_seed + i;
    d.recording = recordDemonstration(link, sim, calibration, models, recognizer, d.script, ro);
    // Scoring only: the person's own account of the grasps they took, reported beside the
    // recognized ones; the robot's observations never read it.
    sim::SimRequest status;
    status.set_get_demonstration(true);
    const sim::SimResponse account = sim.request(status);
    for (const auto& m : account.demonstration().completed()) d.person_grasps.push_back(m.grasp());
    const task::Demonstration obs = observations(d.recording);
    *observed.add_demonstrations() = obs;
    if (obs.moves_size() == int(d.script.size())) {
      d.moves_match = true;
      d.max_position_error_m = d.max_yaw_error_deg = 0;
      for (int k = 0; k < obs.moves_size(); ++k) {
        const task::Move& m = obs.moves(k);
        const sim::DemonstrationMove& s = d.script[size_t(k)];
        d.moves_match = d.moves_match && m.object() == s.object();
        d.max_position_error_m = std::max(d.max_position_error_m, std::hypot(m.x() - s.x(), m.y() - s.y()));
        d.max_yaw_error_deg =
            std::max(d.max_yaw_error_deg, std::abs(task::wrapAngle_deg(m.theta_deg() - s.theta_deg())));
      }
    }
    res.demonstrations.push_back(std::move(d));
  }

  say("learning the task from " + std::to_string(observed.demonstrations_size()) + " observed demonstrations");
  res.task = task::learnTask(task::demonstrationsFromSpec(observed, "the observed demonstrations"), o.learning);
  std::vector<std::string> first_goals, other_goals;
  for (const std::string& g : res.task.goal)
    (res.task.state(g, "goal").object == o.first_object ? first_goals : other_goals).push_back(g);
  res.first_object_first = !first_goals.empty() && !other_goals.empty();
  for (const auto& f : first_goals)
    for (const auto& g : other_goals)
      res.first_object_first = res.first_object_first &&
                               std::find(res.task.constraints.begin(), res.task.constraints.end(),
                                         task::Constraint{f, g}) != res.task.constraints.end();

  say("executing the learned task from configuration " + std::to_string(o.run_start + 1));
  sim.loadScene(teachingScene(o.run_start));
  task::Scene scene = task_robot::imitationScene(o.run_start, o.run_start);
  for (auto& ob : scene.objects) ob.target.reset();
  const std::vector<task::ObjectOrder> orders = task::applyTask(scene, res.task);
  res.run = execute(scene, orders);

  // Scoring only: where the objects really are, against configuration goal.
  robot::revealGroundTruth(sim);
  const task::Scene truth_scene = task_robot::imitationScene(o.run_start, o.goal);
  const auto truth = task_robot::observeObjects(truth_scene, sim.getPoses());
  const task_robot::GoalTolerance tol;
  bool within = true;
  for (size_t k = 0; k < truth.size(); ++k) {
    const task_robot::GoalError e = task_robot::goalError(truth[k].table_pose, *truth_scene.objects[k].target);
    res.run_position_error_m = std::max(res.run_position_error_m, e.position_error_m);
    res.run_yaw_error_deg = std::max(res.run_yaw_error_deg, e.yaw_error_deg);
    within = within && e.position_error_m <= tol.position_m && e.yaw_error_deg <= tol.yaw_deg;
  }
  res.run_success = res.run.success && within;
  return res;
}

}  // namespace apprentice::teaching
