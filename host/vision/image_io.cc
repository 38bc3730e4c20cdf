#include "host/vision/image_io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/files.h"

namespace apprentice::vision {

void checkImage(const cv::Mat& image, const std::string& what, const ImageLimits& lim) {
  if (image.empty()) throw Error(what + ": empty image");
  if (image.depth() != CV_8U) throw Error(what + ": not an 8-bit image");
  if (image.cols < lim.min_side_px || image.rows < lim.min_side_px)
    throw Error(what + ": image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                " px, at least " + std::to_string(lim.min_side_px) + "x" + std::to_string(lim.min_side_px) + " needed");
  if (image.cols > lim.max_side_px || image.rows > lim.max_side_px)
    throw Error(what + ": image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                " px, larger than the limit of " + std::to_string(lim.max_side_px) + " px a side");
  if (static_cast<long long>(image.cols) * image.rows > lim.max_pixels)
    throw Error(what + ": image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                " px, larger than the limit of " + std::to_string(lim.max_pixels) + " pixels");
}

cv::Mat readImage(const std::string& path, const ImageLimits& lim) {
  const std::string bytes = readFile(path);  // names the path when unreadable
  if (bytes.empty()) throw Error(path + ": empty file, not an image");
  std::vector<uint8_t> buf(bytes.begin(), bytes.end());
  // Size first: IMREAD_REDUCED_GRAYSCALE_8 decodes at 1/8 scale, cheaply, so a huge image is
  // refused before it is decoded in full. (Tiny images make the reduced decoder throw; they
  // are small enough to decode directly.)
  cv::Mat small;
  try {
    small = cv::imdecode(buf, cv::IMREAD_REDUCED_GRAYSCALE_8);
  } catch (const cv::Exception&) {
    small.release();
  }
  if (!small.empty() && (static_cast<long long>(small.cols) * 8 > lim.max_side_px + 8 ||
                         static_cast<long long>(small.rows) * 8 > lim.max_side_px + 8))
    throw Error(path + ": image is about " + std::to_string(small.cols * 8) + "x" + std::to_string(small.rows * 8) +
                " px, larger than the limit of " + std::to_string(lim.max_side_px) + " px a side");
  cv::Mat img;
  try {
    img = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(path + ": not a readable image (" + e.msg + ")");
  }
  if (img.empty()) throw Error(path + ": not a readable image");
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 256);
  if (img.depth() != CV_8U) throw Error(path + ": unsupported pixel depth (need 8 or 16 bit)");
  if (img.channels() == 4) {
    cv::Mat bgr;
    cv::cvtColor(img, bgr, cv::COLOR_BGRA2BGR);
    img = bgr;
  } else if (img.channels() == 2) {
    throw Error(path + ": two-channel images are not supported");
  }
  checkImage(img, path, lim);
  return img;
}

void writeImage(const std::string& path, const cv::Mat& image) {
  auto dot = path.rfind('.');
  if (dot == std::string::npos) throw Error(path + ": no image extension (.png, .jpg)");
  std::vector<uint8_t> buf;
  bool ok = false;
  try {
    ok = cv::imencode(path.substr(dot), image, buf);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot encode image (" + e.msg + ")");
  }
  if (!ok) throw Error(path + ": cannot encode image with extension " + path.substr(dot));
  writeFileAtomic(path, std::string(buf.begin(), buf.end()));
}

}  // namespace apprentice::vision
