// Detection-rate evaluation in the manner of Table 3.1 (thesis 3.5.3): every method searches
// every training object in every test image; an object counts as detected when the strongest
// hypothesis lies inside its bounding box (the CODID rule, 3.5.1).
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host/vision/detector.h"

namespace apprentice::vision {

struct BenchObject {
  std::string name;
  cv::Mat bgr;   ///< training image
  cv::Mat mask;  ///< CV_8U object mask
};

struct BenchScene {
  int lighting = 0;                 ///< 0 = training lighting, otherwise changed
  cv::Mat bgr;
  std::vector<cv::Rect> boxes;      ///< per object, in BenchObject order; empty = absent
};

struct BenchRow {
  std::string method;
  double same_lighting = 0;      ///< detection rate in [0, 1]
  double changed_lighting = 0;
  double ms_per_image = 0;       ///< CPU ms searching all objects in one image
  double ms_per_search = 0;      ///< CPU ms for one object in one image
  int searches = 0;
};

/// Methods: the Table 3.1 names (color-histogram, cch, 4d, 5d-gradient, 5d-laplacian, 6d,
/// 10d), "6d-chi-square" (6d voting with eq. 3.2), "6d-shared" (6d with one cluster scheme
/// over all objects, N = 80), "sift" and "orb" (feature matching peers).
const std::vector<std::string>& benchMethodNames();

/// Runs one method. Throws Error for an unknown method.
BenchRow runDetectionBenchmark(const std::string& method, const std::vector<BenchObject>& objects,
                               const std::vector<BenchScene>& scenes, uint64_t seed = 1, int window_px = 40);

/// Speed of one search of `scene` for `object` with an RFCH method (clusters 0 = the method's
/// default N), against a baseline in the same run: OpenCV's normalized cross-correlation
/// template matching of the training image.
struct SpeedFigures {
  double rfch_ms = 0;        ///< median of the repetitions, thread CPU time
  double quantize_ms = 0;    ///< descriptors + quantization part of it
  double descriptors_ms = 0; ///< descriptors alone (median, measured separately)
  double votes_ms = 0;       ///< pair counts, vote matrix and ranked hypotheses from labels
  std::string simd;          ///< vector width of the search kernels (sse2, avx2, avx512)
  double baseline_ms = 0;    ///< cv::matchTemplate TM_CCOEFF_NORMED, median
  int repetitions = 0;
};
SpeedFigures measureSearchSpeed(const BenchObject& object, const cv::Mat& scene, int repetitions,
                                const std::string& method = "6d", int window_px = 40, int clusters = 0);

}  // namespace apprentice::vision
