#include "host/task_robot/world_observer.h"

#include <cmath>

#include "common/error.h"
#include "host/robot/camera_setup.h"
#include "host/robot/demo.h"
#include "host/robot/object_teaching.h"
#include "host/robot/pick_place.h"
#include "host/robot/robot.h"

namespace apprentice::task_robot {

void GroundTruthObserver::check(const task::Scene& scene) { observeObjects(scene, sim_.getPoses()); }

std::vector<ObservedObject> GroundTruthObserver::look(const task::Scene& scene) {
  return observeObjects(scene, sim_.getPoses());
}

HeldObject GroundTruthObserver::held(const std::string& name, const ObservedObject&, const Eigen::Isometry3d&,
                                     const Eigen::Isometry3d& tcp_now) {
  // Where the object really sits in the hand now that it is lifted.
  return {robot::toIsometry(sim_.getPose(name)), tcp_now};
}

VisionObserver::VisionObserver(link::LinkClient& link, vision::Camera& camera,
                               const vision::CalibratedCamera& calibration,
                               const std::vector<vision::TableObject>& models, const VisionObserverOptions& options)
    : link_(link), camera_(camera), calibration_(calibration), models_(models), options_(options) {
  if (!calibration.base_from_camera)
    throw Error("vision observer: the calibration of camera '" + calibration.name +
                "' has no pose on the table (calibrate a fixed scene camera)");
  if (models.empty()) throw Error("vision observer: no object models (teach objects first)");
  if (options.frames < 1 || options.frames > 10) throw Error("vision observer: frames must be 1 to 10");
  if (!std::isfinite(options.table_z_m)) throw Error("vision observer: the table height must be finite");
}

void VisionObserver::check(const task::Scene& scene) {
  std::string taught;
  for (const auto& m : models_) taught += (taught.empty() ? "" : ", ") + m.name;
  for (const auto& ob : scene.objects) {
    bool found = false;
    for (const auto& m : models_) found = found || m.name == ob.name;
    if (!found)
      throw Error("no learned model of object '" + ob.name + "' of the task scene (models of: " + taught + ")");
  }
}

std::vector<ObservedObject> VisionObserver::look(const task::Scene& scene) {
  std::vector<ObservedObject> out(scene.objects.size());
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].name = scene.objects[i].name;
    out[i].seen = false;
  }
  robot::Robot robot(link_);
  // Home first: from there the clear posture is a turn of the base only, away from the table.
  robot.moveJoints(robot::homeJoints());
  robot.moveJoints(robot::cameraClearJoints());
  for (int f = 0; f < options_.frames; ++f) {
    ++frames_;
    for (const vision::PerceivedObject& p : robot::perceiveTable(camera_, calibration_, models_)) {
      for (size_t i = 0; i < out.size(); ++i) {
        if (out[i].seen || p.name != out[i].name) continue;
        const task::ObjectType& type = scene.typeOf(static_cast<int>(i));
        const robot::TablePose at{p.x_m, p.y_m, p.theta_deg * M_PI / 180};
        out[i].pose = robot::standingPose(at, options_.table_z_m, type.height_m);
        out[i].table_pose = tablePoseOf(out[i].pose);
        out[i].tilt_rad = 0.0;  // not measured: perception takes objects as standing upright
        out[i].seen = true;
      }
    }
    bool all = true;
    for (const auto& o : out) all = all && o.seen;
    if (all) break;
  }
  robot.moveJoints(robot::homeJoints());
  return out;
}

HeldObject VisionObserver::held(const std::string&, const ObservedObject& seen, const Eigen::Isometry3d& tcp_at_grasp,
                                const Eigen::Isometry3d&) {
  // The camera does not see into the hand: the object is taken to sit as it stood when seen,
  // relative to the TCP at the moment the jaws closed.
  return {seen.pose, tcp_at_grasp};
}

}  // namespace apprentice::task_robot
