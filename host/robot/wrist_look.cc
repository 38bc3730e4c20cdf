#include "host/robot/wrist_look.h"

#include <cmath>

#include "common/error.h"
#include "host/robot/arm_kinematics.h"
#include "host/robot/demo.h"

namespace apprentice::robot {

void checkWristCamera(const WristCamera& w) {
  if (!w.camera) throw Error("wrist camera: no camera");
  if (!w.calibration.flange_from_camera)
    throw Error("wrist camera: the calibration of '" + w.calibration.name +
                "' has no pose on the flange (camera calibrate --camera wrist)");
  if (!(w.height_above_top_m >= 0.1 && w.height_above_top_m <= 0.6))
    throw Error("wrist camera: the height above the object must be 0.1 to 0.6 m");
  if (!(w.max_shift_m > 0) || !(w.max_turn_deg > 0)) throw Error("wrist camera: the agreement limits must be > 0");
}

Eigen::Isometry3d flangeLookingDownAt(const vision::CalibratedCamera& wrist, const Eigen::Vector3d& point,
                                      double height_m) {
  if (!wrist.flange_from_camera) throw Error("wrist camera: no pose on the flange");
  const Eigen::Isometry3d& F_C = *wrist.flange_from_camera;
  // The camera as it sits with the tool pointing down as at home, then tilted so that its
  // optical axis points straight down.
  const Eigen::Matrix3d R_flange_home = toolDown(flangePose(homeJoints()).linear().col(1));
  const Eigen::Matrix3d R_cam_home = R_flange_home * F_C.linear();
  const Eigen::Matrix3d R_cam =
      Eigen::Quaterniond::FromTwoVectors(R_cam_home.col(2), -Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      R_cam_home;
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  base_from_camera.linear() = R_cam;
  base_from_camera.translation() = point + Eigen::Vector3d(0, 0, height_m);
  return base_from_camera * F_C.inverse();
}

WristLook lookWithWristCamera(link::LinkClient& link, const WristCamera& wrist,
                              const std::vector<vision::TableObject>& models, const std::string& name,
                              const TablePose& seen, double top_z_m) {
  checkWristCamera(wrist);
  Robot robot(link);
  robot.moveTool(tcpOfFlange(flangeLookingDownAt(wrist.calibration, Eigen::Vector3d(seen.x_m, seen.y_m, top_z_m),
                                                 wrist.height_above_top_m)));
  // The frame belongs to the flange pose of the joints read while the arm stands still.
  const vision::CalibratedCamera at =
      vision::cameraAtFlangePose(wrist.calibration, flangePose(jointsOf(waitStill(link))));
  cv::Mat frame;
  if (!wrist.camera->grab(frame)) throw Error(wrist.camera->describe() + ": no frame");
  std::vector<vision::TableObject> model;
  for (const vision::TableObject& m : models)
    if (m.name == name) model.push_back(m);
  if (model.empty()) throw Error("wrist camera: no learned model of object '" + name + "'");
  WristLook look;
  for (const vision::PerceivedObject& p : vision::perceiveTableObjects(at, frame, model)) {
    look.seen = true;
    look.object = p;
  }
  if (look.seen) {
    const double shift = std::hypot(look.object.x_m - seen.x_m, look.object.y_m - seen.y_m);
    const double turn =
        look.object.theta_defined
            ? std::abs(std::remainder(look.object.theta_deg * M_PI / 180 - seen.theta_rad, M_PI)) * 180 / M_PI
            : 0.0;
    look.used = shift <= wrist.max_shift_m && turn <= wrist.max_turn_deg;
  }
  return look;
}

}  // namespace apprentice::robot
