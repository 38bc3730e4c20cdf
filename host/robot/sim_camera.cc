#include "host/robot/sim_camera.h"

#include <cstring>

#include "common/error.h"

namespace apprentice::robot {

cv::Mat imageFromFrame(const sim::CameraFrame& f) {
  const std::string who = "frame of camera '" + f.camera() + "'";
  if (f.encoding() != "bgr8") throw Error(who + ": encoding '" + f.encoding() + "' is not bgr8");
  if (f.width() < 1 || f.height() < 1 || f.width() > 8192 || f.height() > 8192)
    throw Error(who + ": size " + std::to_string(f.width()) + " x " + std::to_string(f.height()) + " out of range");
  const size_t expected = size_t(f.width()) * f.height() * 3;
  if (f.data().size() != expected)
    throw Error(who + ": " + std::to_string(f.data().size()) + " bytes for " + std::to_string(f.width()) + " x " +
                std::to_string(f.height()) + " bgr8 (" + std::to_string(expected) + " expected)");
  cv::Mat image(int(f.height()), int(f.width()), CV_8UC3);
  std::memcpy(image.data, f.data().data(), expected);
  return image;
}

bool SimCamera::grab(cv::Mat& frame) {
  sim::SimRequest req;
  req.set_grab_frame(camera_);
  const sim::SimResponse r = sim_.request(req, 30.0);
  if (!r.has_frame()) throw Error(describe() + ": the answer carries no frame");
  frame = imageFromFrame(r.frame());
  last_time_us_ = r.frame().time_us();
  return true;
}

}  // namespace apprentice::robot
