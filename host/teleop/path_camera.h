// A scene camera placed to watch a teleoperation path. The built-in fixture scenarios lie on
// the far side of the robot from the table's object area that the default scene camera
// watches, so for a scenario the simulator started here gets a scene camera of its own: in
// front of the path (towards -y) and above it, looking down at it at about 50 degrees, with
// the image's x along the base's +x and the image's up along +y. The table is widened to lie
// under the path and the board the camera is calibrated on.
#pragma once
#include <vector>

#include <Eigen/Core>

#include "host/robot/camera_setup.h"
#include "proto/sim.pb.h"

namespace apprentice::teleop {

/// The "scene" camera (640 x 480, 800 px focal length like the default one) looking at the
/// middle of the path's bounding box from 0.70 m in front of it and 0.85 m above. Throws
/// apprentice::Error for a path of fewer than two points or one that is not finite.
sim::CameraSpec cameraOverPath(const std::vector<Eigen::Vector3d>& path_m);

/// `scene` with its cameras replaced by cameraOverPath(path) (the wrist camera is not
/// needed), its table widened (never narrowed) to cover the path and the calibration board's
/// spot with 0.1 m to spare, and the arm at its home posture when the scene does not say.
sim::Scene sceneForPath(sim::Scene scene, const std::vector<Eigen::Vector3d>& path_m);

/// Calibration options for that camera: the board lying on the table where the camera's
/// optical axis meets it, centred there.
robot::CameraSetupOptions calibrationForPath(const std::vector<Eigen::Vector3d>& path_m);

}  // namespace apprentice::teleop
