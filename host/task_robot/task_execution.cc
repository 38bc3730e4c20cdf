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
// Returns false (after opening and retreating) when the jaws closed on nothing.
bool pickAt(robot::Robot& robot, const Eigen::Isometry3d& grasp, const robot::PickPlaceOptions& o) {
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
  if (!closed) robot.openGripper();
  robot.moveTool(above, slow);
  return closed;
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
  // The simulated bodies (sizes) the placement needs, in the planner's object order.
  const sim::Scene bodies = simSceneFor(scene);
  // Every planner object must be in the world before anything moves.
  observeObjects(scene, sim.getPoses());

  RunResult res;
  robot::Robot robot(link);
  const uint64_t t0_us = robot.telemetry().time_us();
  auto finish = [&](Outcome o, const std::string& why) {
    res.outcome = o;
    res.success = o == Outcome::kSuccess;
    res.reason = why;
    res.objects = objectResults(scene, opt.tolerance);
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
      // Check the configuration the simulator reports (ground truth for vision).
      const auto observed = observeObjects(scene, sim.getPoses());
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

      Eigen::Isometry3d held_pose = Eigen::Isometry3d::Identity(), tcp_held = Eigen::Isometry3d::Identity();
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
          before_pick = observeObjects(scene, sim.getPoses());
          const Eigen::Isometry3d tcp = graspTcp(type, grasp, before_pick[st.object].pose, opt.motion.grasp_depth_m);
          if (!pickAt(robot, tcp, opt.motion)) {
            pending = Outcome::kObjectNotFound;
            pending_reason = "F1: gripper closed on nothing at " + es.object;
            res.events.push_back(pending_reason);
            replan = true;
          } else {
            held_pose = robot::toIsometry(sim.getPose(es.object));
            tcp_held = robot.toolPose();
            es.completed = true;
          }
        } else {
          const robot::TablePose target{es.location_pose.x_m, es.location_pose.y_m, es.location_pose.theta_rad};
          pp.place(bodies.objects(st.object), held_pose, tcp_held, target, 0.0);
          es.completed = true;
          const auto after = observeObjects(scene, sim.getPoses());
          // F3: did the pick and place move anything else?
          for (size_t k = 0; k < after.size() && k < before_pick.size(); ++k) {
            if (static_cast<int>(k) == st.object) continue;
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
        res.steps.push_back(es);
        if (replan) break;
      }
      if (opt.after_execution) opt.after_execution(plan_index);
    }
  } catch (const Error& e) {
    return finish(Outcome::kRobotError, e.what());
  }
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
  for (const auto& ob : r.objects) {
    ObjectResultReport* j = o.add_objects();
    j->set_name(ob.name);
    j->set_position_error_m(ob.position_error_m);
    j->set_yaw_error_deg(ob.yaw_error_deg);
    j->set_within_tolerance(ob.within_tolerance);
    tablePose(ob.final_pose, j->mutable_final());
    tablePose(ob.target, j->mutable_target());
  }
  for (const auto& e : r.events) o.add_events(e);
  o.set_sim_time_s(r.sim_time_s);
  return o;
}

}  // namespace apprentice::task_robot
