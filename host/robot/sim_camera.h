// The simulated robot's cameras as the host's vision::Camera: frames read over the
// simulator's sim endpoint, so the code that reads a real camera through OpenCV reads these
// the same way.
#pragma once
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "host/link/sim_client.h"
#include "host/vision/camera.h"
#include "proto/sim.pb.h"

namespace apprentice::robot {

/// The image of a frame from the sim endpoint (8-bit BGR, its own copy). Throws
/// apprentice::Error on an unknown encoding, a size out of range or data of the wrong length.
cv::Mat imageFromFrame(const sim::CameraFrame& frame);

class SimCamera : public vision::Camera {
 public:
  /// camera: the simulator's name for it ("scene" or "wrist"); sim must outlive this.
  SimCamera(link::SimClient& sim, std::string camera) : sim_(sim), camera_(std::move(camera)) {}
  /// Takes a frame now (the simulator renders it between two firmware ticks); never ends.
  /// Throws apprentice::Error when the simulator refuses or sends a bad frame.
  bool grab(cv::Mat& frame) override;
  std::string describe() const override { return "simulated " + camera_ + " camera at " + sim_.url(); }
  /// Firmware time of the last frame (us).
  uint64_t lastTime_us() const { return last_time_us_; }

 private:
  link::SimClient& sim_;
  std::string camera_;
  uint64_t last_time_us_ = 0;
};

}  // namespace apprentice::robot
