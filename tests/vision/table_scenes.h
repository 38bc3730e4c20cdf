// The table perception evaluation's world: a set of textured objects from OpenCV's sample
// images, the scene camera with the arm turned out of its view, learning each object alone
// on the empty table, and random placements of all of them at once. Shared by
// table_perception_test.cc and perception_report.cc so both measure the same thing.
#pragma once
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/error.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/table_object.h"
#include "host/vision/table_perception.h"
#include "sim/board/sim_cameras.h"
#include "sim/robot/sim_world.h"

namespace apprentice::vision::table_scenes {

constexpr double kPi = 3.14159265358979323846;

/// One object of the set: its solid and textures as the simulator takes them.
struct ObjectKind {
  std::string name;
  TableObjectSolid solid;
  std::string texture, texture_top;
  double mass_kg;
};

/// Boxes with photographs on their tops and sides, and a can with a photograph wrapped round
/// (its cap plain). Images chosen for their many SIFT features at the size they appear.
inline std::vector<ObjectKind> objectSet() {
  using S = TableObjectSolid::Shape;
  return {
      {"book", {S::kBox, 0.15, 0.105, 0.04}, "opencv:box.png", "opencv:box.png", 0.3},
      {"graffiti", {S::kBox, 0.13, 0.104, 0.06}, "opencv:graf3.png", "opencv:graf1.png", 0.3},
      {"fruit-box", {S::kBox, 0.12, 0.09, 0.08}, "opencv:fruits.jpg", "opencv:fruits.jpg", 0.3},
      {"baboon-box", {S::kBox, 0.10, 0.10, 0.05}, "opencv:baboon.jpg", "opencv:baboon.jpg", 0.3},
      {"can", {S::kCylinder, 0.08, 0.08, 0.15}, "opencv:messi5.jpg", "", 0.3},
  };
}

/// The arm turned away from the workspace: the shoulder pan by 180 degrees from home points
/// the arm towards +x, out of the scene camera's view of the table in front of it.
inline std::vector<double> armOutOfViewJoints() { return {kPi, -1.571, 1.571, -1.571, -1.571, 0}; }

/// An empty table scene with the arm out of view; the table has a cloth so the background
/// has texture of its own (SIFT features that must not match).
inline sim::Scene emptyScene() {
  sim::Scene s = sim::defaultScene();
  s.mutable_table()->set_texture("opencv:aloeL.jpg");
  s.mutable_table()->set_texture_m_per_px(0.0008);
  s.clear_initial_joints_rad();
  for (double q : armOutOfViewJoints()) s.add_initial_joints_rad(q);
  return s;
}

inline sim::SceneObject sceneObject(const ObjectKind& k, const TableObjectPose& p) {
  sim::SceneObject o;
  o.set_name(k.name);
  o.set_shape(k.solid.shape == TableObjectSolid::Shape::kCylinder ? sim::SceneObject::SHAPE_CYLINDER
                                                                  : sim::SceneObject::SHAPE_BOX);
  o.mutable_size_m()->set_x(k.solid.x_m);
  o.mutable_size_m()->set_y(k.solid.shape == TableObjectSolid::Shape::kCylinder ? k.solid.x_m : k.solid.y_m);
  o.mutable_size_m()->set_z(k.solid.z_m);
  o.set_mass_kg(k.mass_kg);
  o.mutable_pose()->mutable_position_m()->set_x(p.x_m);
  o.mutable_pose()->mutable_position_m()->set_y(p.y_m);
  o.mutable_pose()->mutable_position_m()->set_z(k.solid.z_m / 2);
  const double half = p.theta_deg * kPi / 360;
  o.mutable_pose()->set_qw(std::cos(half));
  o.mutable_pose()->set_qz(std::sin(half));
  o.set_texture(k.texture);
  o.set_texture_top(k.texture_top);
  return o;
}

/// The calibration a perfect calibration would give: the simulator's true camera.
inline CalibratedCamera calibrationFromSpec(const sim::CameraSpec& c) {
  CalibratedCamera cal;
  cal.name = c.name();
  cal.width_px = static_cast<int>(c.width());
  cal.height_px = static_cast<int>(c.height());
  cal.fx_px = c.fx();
  cal.fy_px = c.fy();
  cal.cx_px = c.cx();
  cal.cy_px = c.cy();
  cal.k1 = c.k1();
  cal.k2 = c.k2();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(c.pose().qw(), c.pose().qx(), c.pose().qy(), c.pose().qz()).toRotationMatrix();
  t.translation() << c.pose().position_m().x(), c.pose().position_m().y(), c.pose().position_m().z();
  cal.base_from_camera = t;
  return cal;
}

inline sim::CameraSpec sceneCameraTruth(const sim::SimCameras& cameras, const sim::SimWorld& world) {
  for (const auto& c : cameras.truth(world))
    if (c.name() == "scene") return c;
  throw Error("no scene camera");
}

/// One image of the scene camera.
inline cv::Mat renderScene(sim::SimWorld& world, sim::SimCameras& cameras, const sim::Scene& scene) {
  world.loadScene(scene);
  cameras.loadScene(world.scene());
  return cameras.render("scene", world).bgr;
}

/// Where each object is learned: alone near the middle of the workspace. A box is learned
/// from one view (its top is seen whichever way it turns); the can from eight views an
/// eighth of a turn apart, so its stored features cover the whole wrap, each part seen nearly
/// face-on in one of them (a curved label's features change quickly as it turns away).
inline std::vector<TableObject> learnObjectSet(const CalibratedCamera& cal, const std::vector<ObjectKind>& kinds) {
  sim::SimWorld world;
  sim::SimCameras cameras;
  const cv::Mat background = renderScene(world, cameras, emptyScene());
  std::vector<TableObject> out;
  for (const auto& k : kinds) {
    const bool can = k.solid.shape == TableObjectSolid::Shape::kCylinder;
    const std::vector<double> turns = can ? std::vector<double>{0, 45, 90, 135, 180, 225, 270, 315} : std::vector<double>{0};
    for (size_t i = 0; i < turns.size(); ++i) {
      const TableObjectPose pose{-0.45, -0.05, turns[i]};
      sim::Scene s = emptyScene();
      *s.add_objects() = sceneObject(k, pose);
      const cv::Mat image = renderScene(world, cameras, s);
      if (i == 0) out.push_back(learnTableObject(cal, background, image, pose, k.solid, k.name));
      else addTableObjectView(out.back(), cal, background, image, pose);
    }
  }
  return out;
}

/// A random placement of all the objects: each at a uniformly drawn position in the
/// workspace (x in [-0.65, -0.25], y in [-0.30, 0.20]) with a uniform heading, redrawn until
/// no two footprints' bounding circles come within 1 cm. Fully determined by the seed.
inline std::vector<TableObjectPose> randomPlacement(const std::vector<ObjectKind>& kinds, uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> ux(-0.65, -0.25), uy(-0.30, 0.20), ut(-180, 180);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    std::vector<TableObjectPose> poses;
    bool ok = true;
    for (const auto& k : kinds) {
      const TableObjectPose p{ux(rng), uy(rng), ut(rng)};
      const double r = std::hypot(k.solid.x_m, k.solid.y_m) / 2;
      for (size_t j = 0; j < poses.size(); ++j) {
        const double rj = std::hypot(kinds[j].solid.x_m, kinds[j].solid.y_m) / 2;
        if (std::hypot(p.x_m - poses[j].x_m, p.y_m - poses[j].y_m) < r + rj + 0.01) ok = false;
      }
      poses.push_back(p);
    }
    if (ok) return poses;
  }
  throw Error("no placement found");
}

inline sim::Scene placementScene(const std::vector<ObjectKind>& kinds, const std::vector<TableObjectPose>& poses) {
  sim::Scene s = emptyScene();
  for (size_t i = 0; i < kinds.size(); ++i) *s.add_objects() = sceneObject(kinds[i], poses[i]);
  return s;
}

/// Heading of a ground-truth pose about base z, degrees.
inline double yawDeg(const sim::Pose3& p) {
  const Eigen::Matrix3d R = Eigen::Quaterniond(p.qw(), p.qx(), p.qy(), p.qz()).toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0)) * 180 / kPi;
}

/// |a - b| on the circle, degrees in [0, 180].
inline double angleErrorDeg(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }

}  // namespace apprentice::vision::table_scenes
