// A simulated camera: renders the table scene each grab, with the object poses last set.
#pragma once
#include <string>

#include "sim/camera/pinhole_renderer.h"

namespace apprentice::sim::camera {

class SimulatedCamera {
 public:
  SimulatedCamera(RenderScene scene, PinholeCamera camera, Lighting lighting, RenderOptions options = {})
      : scene_(std::move(scene)), camera_(camera), lighting_(std::move(lighting)), options_(options) {}
  /// Moves the named object; false when no object has that name.
  bool setPose(const std::string& name, const Eigen::Isometry3d& world_from_object);
  void setLighting(const Lighting& l) { lighting_ = l; }
  /// Renders a frame (fresh sensor noise each time); never ends.
  bool grab(cv::Mat& frame);
  std::string describe() const { return "simulated camera (" + lighting_.name + ")"; }
  /// Object index image of the last frame (-1 = none): ground truth for evaluations.
  const cv::Mat& lastObjectIndex() const { return last_index_; }
  const PinholeCamera& camera() const { return camera_; }

 private:
  RenderScene scene_;
  PinholeCamera camera_;
  Lighting lighting_;
  RenderOptions options_;
  cv::Mat last_index_;
  uint64_t frame_ = 0;
};

}  // namespace apprentice::sim::camera
