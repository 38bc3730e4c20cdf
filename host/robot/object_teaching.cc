#include "host/robot/object_teaching.h"

#include <cmath>

#include <Eigen/Geometry>

#include "common/error.h"
#include "host/robot/camera_setup.h"
#include "host/robot/pick_place.h"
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

}  // namespace

vision::TableObjectPose tablePoseOf(const sim::Pose3& p) {
  const Eigen::Isometry3d X = toIsometry(p);
  return {X.translation().x(), X.translation().y(), yawOf(X) * 180 / M_PI};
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
      const vision::TableObjectPose pose{at.x_m, at.y_m, at.theta_deg + 45.0 * k};
      const double bottom_z = o.pose().position_m().z() - o.size_m().z() / 2;
      *placed->mutable_pose() =
          toPose3(standingPose({pose.x_m, pose.y_m, pose.theta_deg * M_PI / 180}, bottom_z, o.size_m().z()));
      poses.push_back(pose);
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
