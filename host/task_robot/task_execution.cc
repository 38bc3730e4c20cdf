#include "host/task_robot/task_execution.h"

#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "host/robot/demo.h"
#include "host/robot/robot.h"
#include "host/task/task_planning.h"

namespace apprentice::task_robot {

const char* outcomeName(Outcome o) {
  switch (o) {
    case Outcome::kSuccess: return "S";
    case Outcome::kObjectNotFound: return "F1";
    case Outcome::kGraspFailure: return "F2";
    case Outcome::kCollision: return "F3";
    case Outcome::kToppled: return "toppled";
    case Outcome::kNoPlan: return "no_plan";
    case Outcome::kRobotError: return "robot_error";
  }
  return "?";
}

namespace {

std::string mm(double m) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.1f mm", m * 1000);
  return b;
}
std::string deg(double d) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.1f deg", d);
  return b;
}

// Top-down pick with a given grasp TCP: open, approach from above, descend, close, lift.
// Returns false (after opening and retreating) when the jaws closed on nothing; sets
// tcp_at_grasp to the TCP pose when the jaws closed.
bool pickAt(robot::Robot& robot, const Eigen::Isometry3d& grasp, const robot::PickPlaceOptions& o,
            Eigen::Isometry3d& tcp_at_grasp) {
  Eigen::Isometry3d above = grasp;
  above.translation().z() += o.approach_height_m;
  robot::MoveOptions mo;
  mo.speed_m_s = o.speed_m_s;
  robot::MoveOptions slow = mo;
  slow.speed_m_s = std::min(0.1, o.speed_m_s);
  robot.openGripper();
  robot.moveTool(above, mo);
  robot.moveTool(grasp, slow);
  const bool closed = robot.closeGripper(o.grip_force_n);
  tcp_at_grasp = robot.toolPose();
  if (!closed) robot.openGripper();
  robot.moveTool(above, slow);
  return closed;
}

std::string unseenNames(const std::vector<ObservedObject>& observed) {
  std::string names;
  for (const auto& o : observed)
    if (!o.seen) names += (names.empty() ? "'" : ", '") + o.name + "'";
  return names;
}

std::vector<ObjectResult> objectResults(const task::Scene& scene, const GoalTolerance& tol) {
  std::vector<ObjectResult> out;
  for (const auto& ob : scene.objects) {
    if (!ob.target) continue;
    const GoalError e = goalError(ob.pose, *ob.target);
    ObjectResult r;
    r.name = ob.name;
    r.position_error_m = e.position_error_m;
    r.yaw_error_deg = e.yaw_error_deg;
    r.within_tolerance = e.position_error_m <= tol.position_m && e.yaw_error_deg <= tol.yaw_deg;
    r.final_pose = ob.pose;
    r.target = *ob.target;
    out.push_back(r);
  }
  return out;
}

}  // namespace

RunResult runTask(link::LinkClient& link, link::SimClient& sim, task::Scene scene,
                  const std::vector<task::ObjectOrder>& orders, const RunOptions& opt) {
  checkGripperFits(scene);
  bool any_target = false;
  for (const auto& ob : scene.objects) any_target = any_target || ob.target.has_value();
  if (!any_target) throw Error("task run: no object of the scene has a target (goal)");
  if (opt.max_replans < 0) throw Error("task run: max_replans must be >= 0");
  GroundTruthObserver ground_truth(sim);
  WorldObserver& observer = opt.observer ? *opt.observer : ground_truth;
  // The simulated bodies (sizes) the placement needs, in the planner's object order.
  const sim::Scene bodies = simSceneFor(scene);
  // Every planner object must be observable before anything moves.
  observer.check(scene);

  RunResult res;
  res.perception = observer.name();
  robot::Robot robot(link);
  const uint64_t t0_us = robot.telemetry().time_us();
  auto finish = [&](Outcome o, const std::string& why) {
    res.outcome = o;
    res.success = o == Outcome::kSuccess;
    res.perceived_success = res.success;
    res.reason = why;
    res.objects = objectResults(scene, opt.tolerance);
    res.perceived_objects = res.objects;
    res.sim_time_s = (robot.telemetry().time_us() - t0_us) * 1e-6;
    return res;
  };
  const double max_tilt_rad = opt.max_tilt_deg * M_PI / 180.0;
  robot::PickPlace pp(robot, opt.motion);
  Outcome pending = Outcome::kGraspFailure;  // what to report when re-plans run out
  std::string pending_reason;

  try {
    if (opt.home_first) robot.moveJoints(robot::homeJoints());
    for (int plan_index = 0;; ++plan_index) {
      // Check the configuration as the observer sees it.
      std::vector<ObservedObject> observed = observer.look(scene);
      if (const std::string missing = unseenNames(observed); !missing.empty())
        return finish(Outcome::kObjectNotFound, "the " + observer.name() + " observer does not find " + missing +
                                                    (plan_index == 0 ? " on the table" : " after plan " +
                                                                           std::to_string(plan_index)));
      for (const auto& o : observed)
        if (o.tilt_rad > max_tilt_rad)
          return finish(Outcome::kToppled, "'" + o.name + "' is tilted " + deg(o.tilt_rad * 180 / M_PI) +
                                               ": no top grasp applies");
      updateScenePoses(scene, observed);
      bool done = true;
      for (const auto& r : objectResults(scene, opt.tolerance)) done = done && r.within_tolerance;
      if (done) return finish(Outcome::kSuccess, "");
      std::string off;
      for (const auto& r : objectResults(scene, opt.tolerance))
        if (!r.within_tolerance)
          off += (off.empty() ? "" : "; ") + r.name + " " + mm(r.position_error_m) + ", " + deg(r.yaw_error_deg) + " off";
      if (plan_index > 0) res.events.push_back("check after plan " + std::to_string(plan_index) + ": " + off);
      if (plan_index > opt.max_replans) {
        return finish(pending, "after " + std::to_string(opt.max_replans) + " re-plans: " + off +
                                   (pending_reason.empty() ? "" : " (last: " + pending_reason + ")"));
      }
      if (plan_index > 0) ++res.replans;
      ++res.plans;
      // An object within tolerance of its goal is at its target for the planner (otherwise a
      // few millimetres would make it a source overlapping its own target).
      task::Scene planning = scene;
      for (auto& ob : planning.objects) {
        if (!ob.target) continue;
        const GoalError e = goalError(ob.pose, *ob.target);
        if (e.position_error_m <= opt.tolerance.position_m && e.yaw_error_deg <= opt.tolerance.yaw_deg)
          ob.pose = *ob.target;
      }
      const task::TaskPlan tp = task::planTask(planning, orders, opt.search);
      if (!tp.result.found) return finish(Outcome::kNoPlan, "no plan: " + tp.reason);
      const task::PlanningProblem& pr = *tp.problem;

      HeldObject held;
      // The latest observation: nothing moves between a look and the next pick, so the pick
      // uses it (with vision, every look is a trip of the arm out of the camera's view).
      std::vector<ObservedObject> before_pick;
      for (const task::PlanStep& st : tp.result.steps) {
        ExecutedStep es;
        es.plan_index = plan_index;
        es.text = task::formatStep(pr, st);
        es.op = task::opName(st.op);
        es.object = scene.objects[st.object].name;
        es.location = pr.locations().at(st.location).name;
        es.grasp = pr.graspName(st.object, st.grasp);
        es.location_pose = pr.locations().at(st.location).pose;
        const task::ObjectType& type = scene.typeOf(st.object);
        const task::Grasp& grasp = type.grasps.at(st.grasp);
        bool replan = false;
        if (st.op == task::Op::kPickUp) {
          before_pick = observed;
          const Eigen::Isometry3d tcp = graspTcp(type, grasp, before_pick[st.object].pose, opt.motion.grasp_depth_m);
          Eigen::Isometry3d tcp_at_grasp;
          if (!pickAt(robot, tcp, opt.motion, tcp_at_grasp)) {
            pending = Outcome::kObjectNotFound;
            pending_reason = "F1: gripper closed on nothing at " + es.object;
            res.events.push_back(pending_reason);
            replan = true;
          } else {
            held = observer.held(es.object, before_pick[st.object], tcp_at_grasp, robot.toolPose());
            es.completed = true;
          }
        } else {
          const robot::TablePose target{es.location_pose.x_m, es.location_pose.y_m, es.location_pose.theta_rad};
          pp.place(bodies.objects(st.object), held.object, held.tcp, target, 0.0);
          es.completed = true;
          const auto after = observer.look(scene);
          observed = after;
          // F1: the camera lost an object (the one put down toppled or fell, or was pushed
          // out of view): re-plan, and the next look decides.
          if (const std::string missing = unseenNames(after); !missing.empty()) {
            pending = Outcome::kObjectNotFound;
            pending_reason = "F1: " + missing + " not found after putting " + es.object + " down at " + es.location;
            res.events.push_back(pending_reason);
            replan = true;
          }
          // F3: did the pick and place move anything else?
          for (size_t k = 0; k < after.size() && k < before_pick.size(); ++k) {
            if (static_cast<int>(k) == st.object || !after[k].seen || !before_pick[k].seen) continue;
            const double d = (after[k].pose.translation() - before_pick[k].pose.translation()).norm();
            if (d > opt.moved_threshold_m) {
              es.disturbed.push_back(after[k].name);
              pending = Outcome::kCollision;
              pending_reason = "F3: moving " + es.object + " displaced " + after[k].name + " by " + mm(d);
              res.events.push_back(pending_reason);
              replan = true;
            }
          }
          // F2: the object did not end where it was put down (slipped or tilted in the hand).
          if (after[st.object].seen) {
            const GoalError e = goalError(after[st.object].table_pose, es.location_pose);
            if (after[st.object].tilt_rad > max_tilt_rad || e.position_error_m > opt.tolerance.position_m ||
                e.yaw_error_deg > opt.tolerance.yaw_deg) {
              if (pending != Outcome::kCollision) pending = Outcome::kGraspFailure;
              const std::string ev = "F2: " + es.object + " put down " + mm(e.position_error_m) + ", " +
                                     deg(e.yaw_error_deg) + " from " + es.location;
              if (pending == Outcome::kGraspFailure) pending_reason = ev;
              res.events.push_back(ev);
              replan = true;
            }
          }
        }
        res.steps.push_back(es);
        if (replan) break;
      }
      if (opt.after_execution) opt.after_execution(plan_index);
    }
  } catch (const Error& e) {
    return finish(Outcome::kRobotError, e.what());
  }
}

void scoreWithGroundTruth(RunResult& r, const task::Scene& scene_in, const std::vector<sim::ObjectPose>& poses,
                          const GoalTolerance& tol) {
  task::Scene scene = scene_in;
  std::string absent;
  for (const auto& ob : scene.objects) {
    bool there = false;
    for (const auto& p : poses) there = there || p.name() == ob.name;
    if (!there) absent += (absent.empty() ? "'" : ", '") + ob.name + "'";
  }
  if (!absent.empty()) {
    // Nothing to score against: the objects the robot could not find are not in the world.
    r.success = false;
    if (r.outcome == Outcome::kSuccess) r.outcome = Outcome::kObjectNotFound;
    r.reason += (r.reason.empty() ? "" : "; ") + std::string("not in the simulator's world: ") + absent;
    return;
  }
  updateScenePoses(scene, observeObjects(scene, poses));
  r.objects = objectResults(scene, tol);
  if (!r.perceived_success) return;  // the robot's failure stands as it classified it
  std::string off;
  for (const auto& o : r.objects)
    if (!o.within_tolerance)
      off += (off.empty() ? "" : "; ") + o.name + " truly " + mm(o.position_error_m) + ", " + deg(o.yaw_error_deg) + " off";
  if (off.empty()) return;
  r.success = false;
  r.outcome = Outcome::kCollision;
  r.reason = "F3: pose estimation: the camera saw every object within tolerance, but " + off;
}

void checkMaxReplans(int max_replans) {
  if (max_replans < 0 || max_replans > 20) throw Error("--max-replans must be in [0, 20]");
}

namespace {
// x, y (m), theta (deg).
void tablePose(const task::Pose2& p, google::protobuf::RepeatedField<double>* to) {
  to->Add(p.x_m);
  to->Add(p.y_m);
  to->Add(p.theta_rad * 180 / M_PI);
}
void objectReport(const ObjectResult& ob, ObjectResultReport* j) {
  j->set_name(ob.name);
  j->set_position_error_m(ob.position_error_m);
  j->set_yaw_error_deg(ob.yaw_error_deg);
  j->set_within_tolerance(ob.within_tolerance);
  tablePose(ob.final_pose, j->mutable_final());
  tablePose(ob.target, j->mutable_target());
}
}  // namespace

TaskRunReport runReport(const RunResult& r) {
  TaskRunReport o;
  o.set_success(r.success);
  o.set_outcome(outcomeName(r.outcome));
  if (!r.reason.empty()) o.mutable_reason()->set_value(r.reason);
  o.set_plans(static_cast<uint32_t>(r.plans));
  o.set_replans(static_cast<uint32_t>(r.replans));
  for (const auto& s : r.steps) {
    ExecutedStepReport* j = o.add_steps();
    j->set_plan(static_cast<uint32_t>(s.plan_index));
    task::PlanStepReport* step = j->mutable_step();
    step->set_op(s.op);
    step->set_object(s.object);
    step->set_location(s.location);
    step->set_grasp(s.grasp);
    step->set_x(s.location_pose.x_m);
    step->set_y(s.location_pose.y_m);
    step->set_theta_deg(s.location_pose.theta_rad * 180 / M_PI);
    j->set_completed(s.completed);
    for (const auto& n : s.disturbed) j->add_disturbed(n);
  }
  for (const auto& ob : r.objects) objectReport(ob, o.add_objects());
  for (const auto& e : r.events) o.add_events(e);
  o.set_sim_time_s(r.sim_time_s);
  o.set_perception(r.perception);
  o.set_perceived_success(r.perceived_success);
  for (const auto& ob : r.perceived_objects) objectReport(ob, o.add_perceived_objects());
  return o;
}

}  // namespace apprentice::task_robot
