// Camera abstraction on the host: frames from an OpenCV capture (a real camera by index, a
// video file, an image-sequence pattern) or from a folder of images.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace apprentice::vision {

class Camera {
 public:
  virtual ~Camera() = default;
  /// Next frame (8-bit BGR or gray); false at the end of the stream. Throws Error on a frame
  /// that cannot be decoded.
  virtual bool grab(cv::Mat& frame) = 0;
  /// What the camera reads, for messages.
  virtual std::string describe() const = 0;
};

/// OpenCV's VideoCapture: "0" = device 0, otherwise a video file or pattern ("img_%03d.png").
/// Throws Error naming the source when it cannot be opened.
class OpenCvCamera : public Camera {
 public:
  explicit OpenCvCamera(const std::string& source);
  ~OpenCvCamera() override;
  bool grab(cv::Mat& frame) override;
  std::string describe() const override { return source_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string source_;
};

/// The images of a folder (png, jpg, jpeg, bmp, ppm, pgm, tif, tiff) in name order.
class ImageFolderCamera : public Camera {
 public:
  /// Throws Error when the folder is missing or holds no images.
  explicit ImageFolderCamera(const std::string& folder);
  bool grab(cv::Mat& frame) override;
  std::string describe() const override { return folder_; }
  const std::vector<std::string>& files() const { return files_; }

 private:
  std::string folder_;
  std::vector<std::string> files_;
  size_t next_ = 0;
};

/// A folder -> ImageFolderCamera; anything else -> OpenCvCamera.
std::unique_ptr<Camera> openCamera(const std::string& source);

}  // namespace apprentice::vision
