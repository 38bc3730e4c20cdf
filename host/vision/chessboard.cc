#include "host/vision/chessboard.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace apprentice::vision {
namespace {

cv::Mat toGray(const cv::Mat& image) {
  if (image.empty()) throw Error("chessboard image is empty");
  if (image.depth() != CV_8U)
    throw Error("chessboard image must be 8-bit, got OpenCV depth " + std::to_string(image.depth()));
  cv::Mat gray;
  switch (image.channels()) {
    case 1: gray = image; break;
    case 3: cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY); break;
    default:
      throw Error("chessboard image must be grey, BGR or BGRA, got " + std::to_string(image.channels()) +
                  " channels");
  }
  return gray;
}

// Shortest distance between neighbouring corners, pixels.
double cornerSpacingPx(const std::vector<cv::Point2f>& p, int cols, int rows) {
  double d = 1e9;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const cv::Point2f& q = p[r * cols + c];
      if (c + 1 < cols) d = std::min(d, double(cv::norm(p[r * cols + c + 1] - q)));
      if (r + 1 < rows) d = std::min(d, double(cv::norm(p[(r + 1) * cols + c] - q)));
    }
  return d;
}

// Mean grey level of a small square patch around pt, clipped to the image.
double patchMean(const cv::Mat& gray, cv::Point2f pt, int radius) {
  const cv::Rect r = cv::Rect(int(std::lround(pt.x)) - radius, int(std::lround(pt.y)) - radius, 2 * radius + 1,
                              2 * radius + 1) & cv::Rect(0, 0, gray.cols, gray.rows);
  return r.area() > 0 ? cv::mean(gray(r))[0] : 0.0;
}

// Puts OpenCV's corner order into the board frame's (chessboard.h). OpenCV returns the
// corners row by row, but which grid corner comes first and which way the rows run depends on
// the view. Two steps fix that:
//  1. Handedness: the camera sees the print, so the board's z points towards it; then x
//     followed by y turns counter-clockwise in the image (y down), a negative cross product.
//     If it is positive, the rows run the wrong way: reverse each row.
//  2. Colour: in the board frame the square with grid index (i, j), between corners
//     (i-1, j-1) and (i, j), is black when i + j is even. Compare the interior squares of
//     each parity; if the "even" ones are the brighter, the board is turned by 180°: reverse
//     the whole list. cols + rows odd makes the two orders differ in exactly this parity.
void toBoardOrder(std::vector<cv::Point2f>& p, const cv::Mat& gray, int cols, int rows) {
  const cv::Point2f a = p[cols - 1] - p[0];
  const cv::Point2f b = p[(rows - 1) * cols] - p[0];
  if (a.x * b.y - a.y * b.x > 0)
    for (int r = 0; r < rows; ++r) std::reverse(p.begin() + r * cols, p.begin() + (r + 1) * cols);
  const int radius = std::max(1, int(0.2 * cornerSpacingPx(p, cols, rows)));
  double sum[2] = {0, 0};
  int n[2] = {0, 0};
  for (int j = 1; j < rows; ++j)
    for (int i = 1; i < cols; ++i) {
      const cv::Point2f centre = 0.25f * (p[(j - 1) * cols + i - 1] + p[(j - 1) * cols + i] +
                                          p[j * cols + i - 1] + p[j * cols + i]);
      const int parity = (i + j) % 2;
      sum[parity] += patchMean(gray, centre, radius);
      ++n[parity];
    }
  if (sum[0] / n[0] > sum[1] / n[1]) std::reverse(p.begin(), p.end());
}

}  // namespace

void checkChessboardSpec(const ChessboardSpec& s) {
  if (s.cols < 3 || s.rows < 3)
    throw Error("chessboard of " + std::to_string(s.cols) + " x " + std::to_string(s.rows) +
                " inner corners: at least 3 along each side needed");
  if ((s.cols + s.rows) % 2 == 0)
    throw Error("chessboard of " + std::to_string(s.cols) + " x " + std::to_string(s.rows) +
                " inner corners: one count must be odd and the other even (e.g. 9 x 6), or the board "
                "looks the same turned by 180° and its origin corner is ambiguous");
  if (!(s.square_m > 0) || !std::isfinite(s.square_m))
    throw Error("chessboard square size must be a positive length in metres, got " + std::to_string(s.square_m));
}

std::vector<cv::Point3f> chessboardCorners(const ChessboardSpec& s) {
  checkChessboardSpec(s);
  std::vector<cv::Point3f> out;
  out.reserve(size_t(s.cols) * s.rows);
  for (int r = 0; r < s.rows; ++r)
    for (int c = 0; c < s.cols; ++c) out.emplace_back(float(c * s.square_m), float(r * s.square_m), 0.0f);
  return out;
}

std::optional<std::vector<cv::Point2f>> findChessboard(const cv::Mat& image, const ChessboardSpec& s) {
  checkChessboardSpec(s);
  const cv::Mat gray = toGray(image);
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
  if (!cv::findChessboardCorners(gray, cv::Size(s.cols, s.rows), corners, flags)) return std::nullopt;
  if (corners.size() != size_t(s.cols) * s.rows) return std::nullopt;
  // The refinement window must stay clear of the neighbouring corners.
  const int half = std::clamp(int(0.45 * cornerSpacingPx(corners, s.cols, s.rows)), 2, 11);
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  toBoardOrder(corners, gray, s.cols, s.rows);
  return corners;
}

}  // namespace apprentice::vision
