// A second look with the wrist camera before a grasp: the scene camera has found the object
// (thesis 5.3.1: RFCH hypotheses, SIFT verification, the pose from the stored view), and the
// arm now holds the wrist camera straight above where it was seen, closer and face on to its
// top, and the same perception runs on that frame with the wrist camera's calibration placed
// at the flange pose the firmware's joints give. The grasp then takes the wrist camera's pose.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "host/link/link_client.h"
#include "host/robot/pick_place.h"
#include "host/robot/robot.h"
#include "host/vision/camera.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/table_object.h"
#include "host/vision/table_perception.h"

namespace apprentice::robot {

/// The wrist camera, as the robot uses it: the camera and its calibration (intrinsics and
/// flange_from_camera, from camera calibrate --camera wrist).
struct WristCamera {
  vision::Camera* camera = nullptr;
  vision::CalibratedCamera calibration;
  /// Height of the camera above the object's top face when it looks (m).
  double height_above_top_m = 0.25;
  /// A wrist pose farther than this from the scene camera's, or turned more (modulo a half
  /// turn), is taken for a mismatch and not used: the grasp keeps the scene camera's pose.
  double max_shift_m = 0.03;
  double max_turn_deg = 10.0;
};

/// Throws apprentice::Error when the wrist camera has no camera, no flange_from_camera, or
/// options out of range.
void checkWristCamera(const WristCamera& wrist);

/// The flange pose from which the wrist camera looks straight down at the point (x, y, z)
/// from `height_m` above it, turned about the vertical as little as possible from the tool
/// orientation at home.
Eigen::Isometry3d flangeLookingDownAt(const vision::CalibratedCamera& wrist, const Eigen::Vector3d& point,
                                      double height_m);

/// What the wrist camera saw.
struct WristLook {
  bool seen = false;             ///< the object was found in the wrist frame
  bool used = false;             ///< and its pose agreed with the scene camera's (max_shift_m, max_turn_deg)
  vision::PerceivedObject object;  ///< valid when seen
};

/// Moves the wrist camera above `seen` (where the scene camera found `name`, whose top is at
/// top_z_m), waits until the arm stands still, reads its joints, grabs one wrist frame and
/// finds the object in it (vision::perceiveTableObjects with the wrist calibration at that
/// flange pose). Leaves the arm there. Throws apprentice::Error when a motion fails or the
/// camera gives no frame.
WristLook lookWithWristCamera(link::LinkClient& link, const WristCamera& wrist,
                              const std::vector<vision::TableObject>& models, const std::string& name,
                              const TablePose& seen, double top_z_m);

}  // namespace apprentice::robot
