#include "host/task_robot/scene_mapping.h"

#include <cmath>

#include "common/error.h"
#include "host/robot/robot.h"
#include "proto/task.pb.h"

namespace apprentice::task_robot {

namespace {
// Simulated gripper (sim/robot/ur5_parameters.h): pads 2 x 1 x 4 cm, open 0.085 m; palm
// 8 x 14 x 12 cm from 3 to 15 cm above the TCP.
constexpr double kOpenWidth_m = 0.085;
constexpr double kPadThickness_m = 0.01;
constexpr double kPadSphereRadius_m = 0.02;
constexpr double kPalmSphereRadius_m = 0.05;
constexpr double kPalmSphereAbove_m = 0.08;
constexpr double kPalmSphereAlong_m = 0.035;
constexpr double kGraspDepth_m = 0.025;

void addGrasp(task::ObjectTypeSpec* t, const std::string& name, double yaw_deg) {
  task::GraspSpec* g = t->add_grasps();
  g->set_name(name);
  g->set_point_x_m(0.0);
  g->set_point_y_m(0.0);
  g->set_yaw_deg(yaw_deg);
  const double c = std::cos(yaw_deg * M_PI / 180.0), s = std::sin(yaw_deg * M_PI / 180.0);
  const double z_grasp = t->height_m() - std::min(kGraspDepth_m, t->height_m() / 2);
  const double pad = kOpenWidth_m / 2 + kPadThickness_m / 2;
  for (double side : {1.0, -1.0}) {  // the two pads, at the grasp height
    auto* sp = g->add_spheres();
    sp->set_x_m(side * pad * c);
    sp->set_y_m(side * pad * s);
    sp->set_z_m(z_grasp);
    sp->set_radius_m(kPadSphereRadius_m);
  }
  for (double side : {1.0, -1.0}) {  // the palm, above
    auto* sp = g->add_spheres();
    sp->set_x_m(side * kPalmSphereAlong_m * c);
    sp->set_y_m(side * kPalmSphereAlong_m * s);
    sp->set_z_m(z_grasp + kPalmSphereAbove_m);
    sp->set_radius_m(kPalmSphereRadius_m);
  }
}

void addType(task::SceneSpec& s, const std::string& name, double sx, double sy, double h) {
  task::ObjectTypeSpec* t = s.add_object_types();
  t->set_name(name);
  t->set_size_x_m(sx);
  t->set_size_y_m(sy);
  t->set_height_m(h);
  addGrasp(t, name + "_center", 0.0);  // jaws across the x side
  addGrasp(t, name + "_side", 90.0);   // jaws across the y side
}

void addObject(task::SceneSpec& s, const std::string& name, double x, double y, double th_deg) {
  auto* o = s.add_objects();
  o->set_name(name);
  o->set_type(name);
  o->set_x(x);
  o->set_y(y);
  o->set_theta_deg(th_deg);
}
}  // namespace

double graspWidth_m(const task::ObjectType& type, const task::Grasp& g) {
  return std::abs(std::cos(g.yaw_rad)) * type.size_m.x() + std::abs(std::sin(g.yaw_rad)) * type.size_m.y();
}

void checkGripperFits(const task::Scene& scene) {
  for (const auto& t : scene.types)
    for (const auto& g : t.grasps) {
      const double w = graspWidth_m(t, g);
      if (w > kMaxGraspWidth_m)
        throw Error("object type '" + t.name + "', grasp '" + g.name + "': closes across " +
                    std::to_string(w) + " m, wider than the parallel jaws take (" +
                    std::to_string(kMaxGraspWidth_m) + " m)");
    }
}

sim::Scene simSceneFor(const task::Scene& scene, const SimSceneOptions& o) {
  checkGripperFits(scene);
  if (!(o.density_kg_m3 > 0) || !std::isfinite(o.density_kg_m3))
    throw Error("object density must be a positive number (kg/m^3)");
  sim::Scene s;
  s.set_name(scene.name.empty() ? "task" : scene.name);
  s.mutable_table()->mutable_size_m()->set_x(1.6);
  s.mutable_table()->mutable_size_m()->set_y(1.2);
  s.mutable_table()->mutable_size_m()->set_z(0.05);
  s.mutable_table()->mutable_center_m()->set_x(-0.2);
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const task::SceneObject& ob = scene.objects[i];
    const task::ObjectType& t = scene.typeOf(static_cast<int>(i));
    sim::SceneObject* so = s.add_objects();
    so->set_name(ob.name);
    so->set_shape(sim::SceneObject::SHAPE_BOX);
    so->mutable_size_m()->set_x(t.size_m.x());
    so->mutable_size_m()->set_y(t.size_m.y());
    so->mutable_size_m()->set_z(t.height_m);
    so->set_mass_kg(o.density_kg_m3 * t.size_m.x() * t.size_m.y() * t.height_m);
    so->set_friction(o.friction);
    auto* p = so->mutable_pose();
    p->mutable_position_m()->set_x(ob.pose.x_m);
    p->mutable_position_m()->set_y(ob.pose.y_m);
    p->mutable_position_m()->set_z(t.height_m / 2);
    p->set_qw(std::cos(ob.pose.theta_rad / 2));
    p->set_qz(std::sin(ob.pose.theta_rad / 2));
    so->set_color(i == 0 ? "#c03020" : i == 1 ? "#30a040" : "#2050c0");
    so->set_texture_top(printedTopOf(t.name));
  }
  return s;
}

std::string printedTopOf(const std::string& type) {
  if (type == "box") return "opencv:graf1.png";
  if (type == "block") return "opencv:graf3.png";
  if (type == "tape") return "opencv:messi5.jpg";
  return "";
}

task::Pose2 tablePoseOf(const Eigen::Isometry3d& T) {
  task::Pose2 p;
  p.x_m = T.translation().x();
  p.y_m = T.translation().y();
  p.theta_rad = std::atan2(T.linear()(1, 0), T.linear()(0, 0));
  return p;
}

double tilt_rad(const Eigen::Isometry3d& T) {
  return std::acos(std::clamp(T.linear()(2, 2), -1.0, 1.0));
}

std::vector<ObservedObject> observeObjects(const task::Scene& scene,
                                           const std::vector<sim::ObjectPose>& poses) {
  std::vector<ObservedObject> out;
  for (const auto& ob : scene.objects) {
    const sim::ObjectPose* found = nullptr;
    for (const auto& p : poses)
      if (p.name() == ob.name) found = &p;
    if (!found)
      throw Error("object '" + ob.name + "' of the task scene is not in the simulator's world");
    ObservedObject o;
    o.name = ob.name;
    const auto& q = found->pose();
    if (!std::isfinite(q.position_m().x()) || !std::isfinite(q.position_m().y()) ||
        !std::isfinite(q.position_m().z()) || !std::isfinite(q.qw()))
      throw Error("the simulator reports a non-finite pose for '" + ob.name + "'");
    o.pose.linear() = Eigen::Quaterniond(q.qw(), q.qx(), q.qy(), q.qz()).normalized().toRotationMatrix();
    o.pose.translation() << q.position_m().x(), q.position_m().y(), q.position_m().z();
    o.table_pose = tablePoseOf(o.pose);
    o.tilt_rad = tilt_rad(o.pose);
    out.push_back(o);
  }
  return out;
}

void updateScenePoses(task::Scene& scene, const std::vector<ObservedObject>& observed) {
  for (const auto& o : observed)
    if (o.seen) scene.objects.at(scene.objectIndex(o.name, "observed object")).pose = o.table_pose;
}

GoalError goalError(const task::Pose2& a, const task::Pose2& t) {
  GoalError e;
  e.position_error_m = std::hypot(a.x_m - t.x_m, a.y_m - t.y_m);
  // A box looks the same after a half turn (eq. of the placement check in host/robot/demo).
  double d = std::abs(task::wrapAngle_rad(a.theta_rad - t.theta_rad));
  d = std::min(d, M_PI - d);
  e.yaw_error_deg = d * 180.0 / M_PI;
  return e;
}

Eigen::Isometry3d graspTcp(const task::ObjectType& type, const task::Grasp& g,
                           const Eigen::Isometry3d& pose, double depth_m) {
  Eigen::Vector3d jaw = pose.linear() * Eigen::Vector3d(std::cos(g.yaw_rad), std::sin(g.yaw_rad), 0.0);
  jaw.z() = 0.0;
  if (jaw.norm() < 1e-6) throw Error("object of type '" + type.name + "' is not standing upright");
  jaw.normalize();
  if (jaw.x() < 0.0) jaw = -jaw;  // smaller wrist turn from home (jaws along +x)
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = robot::toolDown(jaw);
  const Eigen::Vector3d point = pose * Eigen::Vector3d(g.point_m.x(), g.point_m.y(), 0.0);
  const double top = pose.translation().z() + type.height_m / 2;
  T.translation() << point.x(), point.y(), top - std::min(depth_m, type.height_m / 2);
  return T;
}

task::SceneSpec robotSceneSpec() {
  task::SceneSpec s;
  s.set_name("simulated_arm");
  auto* ws = s.mutable_workspace();
  ws->set_x_min_m(-0.65);
  ws->set_x_max_m(-0.30);
  ws->set_y_min_m(-0.30);
  ws->set_y_max_m(0.20);
  ws->set_base_x_m(0.0);
  ws->set_base_y_m(0.0);
  ws->set_reach_min_m(0.30);
  ws->set_reach_max_m(0.75);
  ws->set_wrist_yaw_limit_deg(180.0);
  addType(s, "box", 0.05, 0.07, 0.10);
  addType(s, "block", 0.04, 0.06, 0.05);
  addType(s, "tape", 0.06, 0.06, 0.05);
  addObject(s, "box", -0.56, -0.20, 0.0);
  addObject(s, "block", -0.56, -0.05, 0.0);
  addObject(s, "tape", -0.56, 0.10, 0.0);
  return s;
}

}  // namespace apprentice::task_robot
