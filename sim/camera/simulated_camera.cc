#include "sim/camera/simulated_camera.h"

namespace apprentice::sim::camera {

bool SimulatedCamera::setPose(const std::string& name, const Eigen::Isometry3d& T) {
  for (auto& o : scene_.objects)
    if (o.name == name) {
      o.world_from_object = T;
      return true;
    }
  return false;
}

bool SimulatedCamera::grab(cv::Mat& frame) {
  RenderOptions o = options_;
  o.seed = options_.seed + frame_++;
  RenderOutput out = render(scene_, camera_, lighting_, o);
  frame = out.bgr;
  last_index_ = out.object_index;
  return true;
}

}  // namespace apprentice::sim::camera
