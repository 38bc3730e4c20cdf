#include "host/robot/demo.h"

#include <cmath>

#include "common/error.h"

namespace apprentice::robot {

namespace {
sim::SceneObject makeObject(const std::string& name, sim::SceneObject::Shape shape, double sx,
                            double sy, double sz, double mass, double x, double y, double yaw,
                            const std::string& color) {
  sim::SceneObject o;
  o.set_name(name);
  o.set_shape(shape);
  o.mutable_size_m()->set_x(sx);
  o.mutable_size_m()->set_y(sy);
  o.mutable_size_m()->set_z(sz);
  o.set_mass_kg(mass);
  auto* p = o.mutable_pose();
  p->mutable_position_m()->set_x(x);
  p->mutable_position_m()->set_y(y);
  p->mutable_position_m()->set_z(sz / 2);
  p->set_qw(std::cos(yaw / 2));
  p->set_qz(std::sin(yaw / 2));
  o.set_color(color);
  return o;
}
}  // namespace

Joints homeJoints() { return {0.0, -1.571, 1.571, -1.571, -1.571, 0.0}; }

sim::Scene demoScene() {
  sim::Scene s;
  s.set_name("demo");
  s.mutable_table()->mutable_size_m()->set_x(1.6);
  s.mutable_table()->mutable_size_m()->set_y(1.2);
  s.mutable_table()->mutable_size_m()->set_z(0.05);
  s.mutable_table()->mutable_center_m()->set_x(-0.2);
  // Printed faces from OpenCV's sample photographs, so the cameras can tell them apart.
  sim::SceneObject box = makeObject("box", sim::SceneObject::SHAPE_BOX, 0.05, 0.07, 0.10, 0.25,
                                    -0.50, -0.20, 0.2, "#c03020");
  box.set_texture("opencv:graf3.png");
  box.set_texture_top("opencv:graf1.png");
  *s.add_objects() = box;
  sim::SceneObject can = makeObject("can", sim::SceneObject::SHAPE_CYLINDER, 0.06, 0.06, 0.12,
                                    0.30, -0.35, -0.30, 0.0, "#2050c0");
  can.set_texture("opencv:messi5.jpg");
  *s.add_objects() = can;
  sim::SceneObject block = makeObject("block", sim::SceneObject::SHAPE_BOX, 0.06, 0.06, 0.06, 0.20,
                                      -0.60, 0.05, 0.0, "#30a040");
  block.set_texture("opencv:baboon.jpg");
  *s.add_objects() = block;
  return s;
}

const sim::SceneObject& findObject(const sim::Scene& scene, const std::string& name) {
  std::string names;
  for (const auto& o : scene.objects()) {
    if (o.name() == name) return o;
    names += (names.empty() ? "" : ", ") + o.name();
  }
  throw Error("no object '" + name + "' in scene '" + scene.name() + "' (objects: " + names + ")");
}

PlaceResult measurePlacement(const sim::SceneObject& obj, const Eigen::Isometry3d& actual,
                             const TablePose& target, double table_z_m) {
  PlaceResult r;
  const Eigen::Vector3d goal(target.x_m, target.y_m, table_z_m + obj.size_m().z() / 2);
  r.final_position_m = actual.translation();
  r.position_error_m = (actual.translation() - goal).norm();
  r.final_theta_deg = yawOf(actual) * 180.0 / M_PI;
  const Eigen::Matrix3d Rt = Eigen::AngleAxisd(target.theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double err = Eigen::AngleAxisd(actual.linear() * Rt.transpose()).angle();
  if (obj.shape() == sim::SceneObject::SHAPE_BOX) {
    const Eigen::Matrix3d Rflip = Rt * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    err = std::min(err, Eigen::AngleAxisd(actual.linear() * Rflip.transpose()).angle());
  } else {
    // A cylinder looks the same at any yaw: only its tilt counts.
    err = std::acos(std::clamp(actual.linear()(2, 2), -1.0, 1.0));
  }
  r.orientation_error_deg = std::abs(err) * 180.0 / M_PI;
  r.success = r.position_error_m <= kPlaceTolerance_m && r.orientation_error_deg <= kPlaceTolerance_deg;
  return r;
}

PlaceResult pickAndPlace(link::LinkClient& link, link::SimClient& sim, const sim::Scene& scene,
                         const std::string& name, const TablePose& target,
                         const PickPlaceOptions& o) {
  const sim::SceneObject& obj = findObject(scene, name);
  const double table_z = scene.has_table() ? scene.table().center_m().z() : 0.0;
  const uint64_t t0 = sim.getTime_us();
  Robot robot(link);
  robot.moveJoints(homeJoints());
  PickPlace pp(robot, o);
  pp.pick(obj, toIsometry(sim.getPose(name)));
  // Where the object sits in the hand now that it is lifted.
  const Eigen::Isometry3d held = toIsometry(sim.getPose(name));
  const Eigen::Isometry3d tcp = robot.toolPose();
  pp.place(obj, held, tcp, target, table_z);
  robot.moveJoints(homeJoints());
  PlaceResult r = measurePlacement(obj, toIsometry(sim.getPose(name)), target, table_z);
  r.sim_time_s = (sim.getTime_us() - t0) * 1e-6;
  return r;
}

}  // namespace apprentice::robot
