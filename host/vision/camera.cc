#include "host/vision/camera.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <opencv2/videoio.hpp>

#include "common/error.h"
#include "host/vision/image_io.h"

namespace apprentice::vision {

struct OpenCvCamera::Impl {
  cv::VideoCapture cap;
};

OpenCvCamera::OpenCvCamera(const std::string& source) : impl_(std::make_unique<Impl>()), source_(source) {
  if (source.empty()) throw Error("camera: empty source");
  const bool index = std::all_of(source.begin(), source.end(), [](unsigned char c) { return std::isdigit(c); });
  bool ok = false;
  try {
    ok = index ? impl_->cap.open(std::stoi(source)) : impl_->cap.open(source);
  } catch (const cv::Exception& e) {
    throw Error("camera '" + source + "': " + e.msg);
  }
  if (!ok || !impl_->cap.isOpened()) throw Error("camera '" + source + "' cannot be opened");
}

OpenCvCamera::~OpenCvCamera() = default;

bool OpenCvCamera::grab(cv::Mat& frame) {
  if (!impl_->cap.read(frame) || frame.empty()) return false;
  checkImage(frame, "camera '" + source_ + "' frame");
  return true;
}

ImageFolderCamera::ImageFolderCamera(const std::string& folder) : folder_(folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw Error("camera folder '" + folder + "' does not exist");
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm" ||
                                ext == ".pgm" || ext == ".tif" || ext == ".tiff"))
      files_.push_back(e.path().string());
  }
  std::sort(files_.begin(), files_.end());
  if (files_.empty()) throw Error("camera folder '" + folder + "' holds no images");
}

bool ImageFolderCamera::grab(cv::Mat& frame) {
  if (next_ >= files_.size()) return false;
  frame = readImage(files_[next_++]);
  return true;
}

std::unique_ptr<Camera> openCamera(const std::string& source) {
  std::error_code ec;
  if (std::filesystem::is_directory(source, ec)) return std::make_unique<ImageFolderCamera>(source);
  return std::make_unique<OpenCvCamera>(source);
}

}  // namespace apprentice::vision
