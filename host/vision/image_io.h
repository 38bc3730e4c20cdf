// Reading images from outside with every failure named (unreadable, empty, one
// pixel, huge, grayscale where colour is needed).
#pragma once
#include <string>

#include <opencv2/core.hpp>

namespace apprentice::vision {

struct ImageLimits {
  int min_side_px = 8;             ///< smaller images cannot hold one cooccurrence window
  int max_side_px = 8192;
  long long max_pixels = 16777216; ///< 16 Mpx (4096 x 4096): a 6-D descriptor image is then 400 MB
};

/// Reads an 8-bit image (colour as BGR, or 1-channel gray when the file is gray). Throws Error
/// naming the path when it is missing, not an image, too small or too large. The header is
/// checked before decoding, so a huge image is refused without allocating it.
cv::Mat readImage(const std::string& path, const ImageLimits& limits = {});

/// Checks an in-memory image against the limits; `what` names it in the message.
void checkImage(const cv::Mat& image, const std::string& what, const ImageLimits& limits = {});

/// Writes an image atomically; throws Error naming the path (unknown extension, I/O).
void writeImage(const std::string& path, const cv::Mat& image);

}  // namespace apprentice::vision
