// Pick and place with the robot's own eyes: the arm parks out of the scene camera's view, the
// camera finds the object, the arm picks it where it was seen and places it, parks again, and
// the camera checks the result; when the object is not where it should be (a slip, a tilt, a
// push), the robot picks it up again from where it now sees it. With a wrist camera, each pick
// is preceded by a closer look from above (wrist_look.h) whose pose the grasp takes when it
// agrees with the scene camera's. No ground truth is read.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "host/link/link_client.h"
#include "host/robot/pick_place.h"
#include "host/robot/wrist_look.h"
#include "host/vision/camera.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/table_object.h"
#include "proto/sim.pb.h"

namespace apprentice::robot {

struct VisionPickPlaceOptions {
  PickPlaceOptions motion;
  int max_attempts = 3;           ///< picks before giving up (the first and the corrections)
  double tolerance_m = 0.01;      ///< a perceived result farther than this is corrected
  double tolerance_deg = 5.0;
  /// Look again with the wrist camera before each pick (unset: pick where the scene camera saw).
  std::optional<WristCamera> wrist;
};

struct VisionPickPlaceResult {
  bool seen = false;              ///< the object was found before the first pick
  TablePose perceived_pick;       ///< where the camera saw it before the first pick
  bool placed = false;            ///< the camera saw it within tolerance of the target at the end
  TablePose perceived_final;      ///< where the camera saw it last (valid if seen_final)
  bool seen_final = false;
  int attempts = 0;               ///< picks made
  /// With a wrist camera: where it saw the object before the first pick (valid if
  /// wrist_seen), and how many of the picks took the wrist camera's pose.
  bool wrist_seen = false;
  vision::PerceivedObject perceived_wrist;
  int wrist_used = 0;
};

/// Heading difference (deg) modulo the object's symmetry: a half turn for a box; 0 for a
/// cylinder, which looks the same at any heading.
double headingError_deg(const sim::SceneObject& object, double a_rad, double b_rad);

/// Moves `object` (its solid from the scene) to `target` as the scene camera sees it. Throws
/// apprentice::Error when the object is not seen, the gripper closes on nothing, or a motion
/// fails.
VisionPickPlaceResult pickAndPlaceWithVision(link::LinkClient& link, vision::Camera& camera,
                                             const vision::CalibratedCamera& calibration,
                                             const std::vector<vision::TableObject>& objects,
                                             const sim::SceneObject& object, const TablePose& target,
                                             double table_z_m, const VisionPickPlaceOptions& options = {});

}  // namespace apprentice::robot
