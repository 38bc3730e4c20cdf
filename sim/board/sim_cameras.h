// The simulated robot's cameras: a calibrated scene camera over the table and a camera on the
// arm's last link, each rendering the live Simbody scene (table cloth, textured objects, the
// arm and its gripper, a calibration target when one is shown) with the distortion, blur,
// noise and exposure of a real camera. A camera is a board device that the firmware does not
// see: like a USB camera on the host's bus, its frames go to the host on the sim endpoint.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "proto/sim.pb.h"
#include "sim/camera/pinhole_renderer.h"
#include "sim/robot/sim_world.h"

namespace apprentice::sim {

/// The board's cameras when a scene names none: "scene", 640 x 480 looking down at the
/// workspace in front of the arm from 0.95 m, and "wrist", 640 x 480 on the flange beside the
/// palm, looking along the tool axis.
std::vector<CameraSpec> defaultCameras();

/// Checks a camera as SimCameras takes it and throws apprentice::Error naming the camera and
/// field at fault: a name, size 16..4096 px, positive finite focal lengths, the principal
/// point inside the image, |k1|, |k2| < 1, a unit quaternion, noise and blur >= 0, exposure
/// >= 0 (0 = 1). Returns it with the quaternion normalized and the exposure filled in.
CameraSpec validateCamera(const CameraSpec& camera);

/// An image from "opencv:NAME" (OpenCV's sample images) or a file path, 8-bit BGR. Throws
/// apprentice::Error naming what is missing or unreadable.
cv::Mat loadTexture(const std::string& source);

class SimCameras {
 public:
  SimCameras();
  /// Takes the scene's textures and cameras (the default cameras when it names none); the
  /// target is hidden again. Throws apprentice::Error on a missing texture, a bad colour or a
  /// bad camera; the previous scene's stay then.
  void loadScene(const Scene& scene);

  /// Renders the named camera's view of the world now: an image for the host, taken at
  /// firmware time time_us. Throws apprentice::Error for an unknown camera.
  /// `person` are solids of a person in the view (the demonstrating hand, sim/person), drawn
  /// in the glove's colour.
  CameraFrame grab(const std::string& camera, const SimWorld& world, uint64_t time_us,
                   const std::vector<VisualPart>& person = {});
  /// The same view with its object-index image (scene objects by index, -1 elsewhere: the
  /// robot and the person read as background), for tests and evaluations; one fresh noise
  /// draw per call.
  camera::RenderOutput render(const std::string& camera, const SimWorld& world,
                              const std::vector<VisualPart>& person = {});

  /// Shows the calibration target (or hides it when it has no squares), in the base frame or
  /// held before a camera. Throws apprentice::Error on a bad target (fewer than 2 x 2 or more
  /// than 40 x 40 squares, a square outside 1 mm .. 0.5 m, an unknown camera).
  void showTarget(const CalibrationTarget& target);
  /// The cameras' true specs, every pose in the base frame (the wrist camera's where the arm
  /// is now): ground truth, to check a calibration.
  std::vector<CameraSpec> truth(const SimWorld& world) const;
  const std::vector<CameraSpec>& cameras() const { return cameras_; }

 private:
  const CameraSpec& find(const std::string& name) const;
  Eigen::Isometry3d baseFromCamera(const CameraSpec& spec, const SimWorld& world) const;

  std::vector<CameraSpec> cameras_;
  std::vector<camera::TexturedObject> objects_;  // the scene's, poses set at each render
  camera::Table table_;
  camera::TexturedObject target_;
  Eigen::Isometry3d target_pose_ = Eigen::Isometry3d::Identity();     // printed face's centre
  Eigen::Isometry3d target_from_box_ = Eigen::Isometry3d::Identity();  // the plate's centre
  std::string target_camera_;  // the pose is in this camera's frame; empty: the base frame
  bool target_shown_ = false;
  cv::Mat link_colour_, gripper_colour_, glove_colour_;
  uint64_t frames_ = 0;  // noise seed of the next frame
};

}  // namespace apprentice::sim
