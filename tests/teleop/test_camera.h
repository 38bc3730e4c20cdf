// A located scene camera for the teleoperation tests: the simulator's camera spec taken as the
// host's calibration (exact intrinsics and pose), optionally with radial distortion.
#pragma once
#include <Eigen/Geometry>

#include "host/teleop/path_camera.h"
#include "host/fixture/synthetic_operator.h"
#include "host/vision/camera_calibration.h"

namespace apprentice::teleop::test {

inline vision::CalibratedCamera calibrationOf(const sim::CameraSpec& s, double k1 = 0) {
  vision::CalibratedCamera c;
  c.name = s.name();
  c.width_px = static_cast<int>(s.width());
  c.height_px = static_cast<int>(s.height());
  c.fx_px = s.fx();
  c.fy_px = s.fy();
  c.cx_px = s.cx();
  c.cy_px = s.cy();
  c.k1 = k1;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(s.pose().qw(), s.pose().qx(), s.pose().qy(), s.pose().qz()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(s.pose().position_m().x(), s.pose().position_m().y(), s.pose().position_m().z());
  c.base_from_camera = T;
  return c;
}

/// The camera teleop places over the built-in `following` path.
inline vision::CalibratedCamera followingCamera(double k1 = 0) {
  return calibrationOf(cameraOverPath(fixture::narrowWorkspaceWaypoints()), k1);
}

}  // namespace apprentice::teleop::test
