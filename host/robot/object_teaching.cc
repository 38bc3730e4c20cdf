#include "host/robot/object_teaching.h"

#include <cmath>

#include <Eigen/Geometry>

#include "common/error.h"
#include "host/robot/sim_camera.h"

namespace apprentice::robot {
namespace {

cv::Mat snapWith(link::SimClient& sim, const sim::Scene& scene) {
  sim.loadScene(scene);
  SimCamera camera(sim, "scene");
  cv::Mat frame;
  camera.grab(frame);
  return frame;
}

sim::Scene withoutObjects(const sim::Scene& scene) {
  sim::Scene s = scene;
  s.clear_objects();
  return s;
}

}  // namespace

vision::TableObjectPose tablePoseOf(const sim::Pose3& p) {
  const Eigen::Quaterniond q(p.qw(), p.qx(), p.qy(), p.qz());
  const Eigen::Vector3d x = q.normalized() * Eigen::Vector3d::UnitX();
  return {p.position_m().x(), p.position_m().y(), std::atan2(x.y(), x.x()) * 180 / M_PI};
}

vision::TableObjectSolid solidOf(const sim::SceneObject& o) {
  vision::TableObjectSolid s;
  s.shape = o.shape() == sim::SceneObject::SHAPE_CYLINDER ? vision::TableObjectSolid::Shape::kCylinder
                                                           : vision::TableObjectSolid::Shape::kBox;
  s.x_m = o.size_m().x();
  s.y_m = o.shape() == sim::SceneObject::SHAPE_CYLINDER ? o.size_m().x() : o.size_m().y();
  s.z_m = o.size_m().z();
  return s;
}

TaughtObjects teachSceneObjects(link::SimClient& sim, const sim::Scene& scene,
                                const vision::CalibratedCamera& calibration) {
  const cv::Mat background = snapWith(sim, withoutObjects(scene));
  TaughtObjects taught;
  for (const sim::SceneObject& o : scene.objects()) {
    const bool cylinder = o.shape() == sim::SceneObject::SHAPE_CYLINDER;
    const int turns = cylinder ? 8 : 1;
    const vision::TableObjectPose at = tablePoseOf(o.pose());
    std::vector<vision::TableObjectPose> poses;
    std::vector<cv::Mat> images;
    for (int k = 0; k < turns; ++k) {
      sim::Scene alone = withoutObjects(scene);
      sim::SceneObject* placed = alone.add_objects();
      *placed = o;
      const double yaw = (at.theta_deg + 45.0 * k) * M_PI / 180;
      placed->mutable_pose()->set_qw(std::cos(yaw / 2));
      placed->mutable_pose()->set_qx(0);
      placed->mutable_pose()->set_qy(0);
      placed->mutable_pose()->set_qz(std::sin(yaw / 2));
      poses.push_back({at.x_m, at.y_m, at.theta_deg + 45.0 * k});
      images.push_back(snapWith(sim, alone));
    }
    try {
      vision::TableObject learned =
          vision::learnTableObject(calibration, background, images[0], poses[0], solidOf(o), o.name());
      for (size_t k = 1; k < images.size(); ++k)
        vision::addTableObjectView(learned, calibration, background, images[k], poses[k]);
      taught.learned.push_back(std::move(learned));
    } catch (const Error& e) {
      taught.not_learned.emplace_back(o.name(), e.what());
    }
  }
  sim.loadScene(scene);
  return taught;
}

std::vector<vision::PerceivedObject> perceiveTable(vision::Camera& camera, const vision::CalibratedCamera& calibration,
                                                   const std::vector<vision::TableObject>& objects) {
  cv::Mat frame;
  if (!camera.grab(frame)) throw Error(camera.describe() + ": no frame");
  return vision::perceiveTableObjects(calibration, frame, objects);
}

}  // namespace apprentice::robot
