#include "host/robot/vision_pick_place.h"

#include <cmath>
#include <optional>

#include "common/error.h"
#include "host/robot/camera_setup.h"
#include "host/robot/demo.h"
#include "host/robot/object_teaching.h"

namespace apprentice::robot {
namespace {

std::optional<TablePose> look(Robot& robot, vision::Camera& camera, const vision::CalibratedCamera& cal,
                              const std::vector<vision::TableObject>& objects, const std::string& name) {
  robot.moveJoints(cameraClearJoints());
  for (const vision::PerceivedObject& p : perceiveTable(camera, cal, objects))
    if (p.name == name) return TablePose{p.x_m, p.y_m, p.theta_deg * M_PI / 180};
  return std::nullopt;
}

}  // namespace

double headingError_deg(const sim::SceneObject& o, double a_rad, double b_rad) {
  if (o.shape() == sim::SceneObject::SHAPE_CYLINDER) return 0.0;
  const double d = std::remainder(a_rad - b_rad, M_PI);
  return std::abs(d) * 180 / M_PI;
}

VisionPickPlaceResult pickAndPlaceWithVision(link::LinkClient& link, vision::Camera& camera,
                                             const vision::CalibratedCamera& cal,
                                             const std::vector<vision::TableObject>& objects,
                                             const sim::SceneObject& object, const TablePose& target,
                                             double table_z_m, const VisionPickPlaceOptions& o) {
  Robot robot(link);
  VisionPickPlaceResult r;
  std::optional<TablePose> seen = look(robot, camera, cal, objects, object.name());
  if (!seen) throw Error("the scene camera does not see '" + object.name() + "' on the table");
  r.seen = true;
  r.perceived_pick = *seen;
  PickPlace pp(robot, o.motion);
  while (r.attempts < o.max_attempts) {
    robot.moveJoints(homeJoints());
    TablePose pick_at = *seen;
    if (o.wrist) {
      const WristLook w = lookWithWristCamera(link, *o.wrist, objects, object.name(), *seen,
                                              table_z_m + object.size_m().z());
      if (r.attempts == 0) {
        r.wrist_seen = w.seen;
        r.perceived_wrist = w.object;
      }
      if (w.used) {
        pick_at = {w.object.x_m, w.object.y_m, w.object.theta_deg * M_PI / 180};
        ++r.wrist_used;
      }
    }
    const Eigen::Isometry3d at = standingPose(pick_at, table_z_m, object.size_m().z());
    const Eigen::Isometry3d tcp = pp.pick(object, at);
    ++r.attempts;
    // The object is taken to sit in the hand as it stood when seen.
    pp.place(object, at, tcp, target, table_z_m);
    robot.moveJoints(homeJoints());
    seen = look(robot, camera, cal, objects, object.name());
    r.seen_final = seen.has_value();
    if (!seen) break;
    r.perceived_final = *seen;
    const double d = std::hypot(seen->x_m - target.x_m, seen->y_m - target.y_m);
    if (d <= o.tolerance_m && headingError_deg(object, seen->theta_rad, target.theta_rad) <= o.tolerance_deg) {
      r.placed = true;
      break;
    }
  }
  return r;
}

}  // namespace apprentice::robot
