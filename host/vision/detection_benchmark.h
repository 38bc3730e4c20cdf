// Detection-rate evaluation in the manner of Table 3.1 (thesis 3.5.3): every method searches
// every training object in every test image; an object counts as detected when the strongest
// hypothesis lies inside its bounding box (the CODID rule, 3.5.1).
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host/vision/detector.h"
#include "proto/vision_report.pb.h"

namespace apprentice::vision {

/// One object to find: its training image.
struct BenchObject {
  std::string name;  ///< object name
  cv::Mat bgr;   ///< training image
  cv::Mat mask;  ///< CV_8U object mask
};

/// One test image with the objects' boxes.
struct BenchScene {
  int lighting = 0;                 ///< 0 = training lighting, otherwise changed
  cv::Mat bgr;                      ///< the image
  std::vector<cv::Rect> boxes;      ///< per object, in BenchObject order; empty = absent
};

/// Methods: the Table 3.1 names (color-histogram, cch, 4d, 5d-gradient, 5d-laplacian, 6d,
/// 10d), "6d-chi-square" (6d voting with eq. 3.2), "6d-shared" (6d with one cluster scheme
/// over all objects, N = 80), "sift" and "orb" (feature matching peers).
const std::vector<std::string>& benchMethodNames();

/// Runs one method: its detection rates under the training and the changed lighting, and the
/// thread CPU time of the searches. Throws Error for an unknown method.
DetectionRateReport runDetectionBenchmark(const std::string& method, const std::vector<BenchObject>& objects,
                               const std::vector<BenchScene>& scenes, uint64_t seed = 1, int window_px = 40);

/// Speed of one search of `scene` for `object` with an RFCH method (clusters 0 = the method's
/// default N), against a baseline in the same run: OpenCV's normalized cross-correlation
/// template matching of the training image (cv::matchTemplate TM_CCOEFF_NORMED). Every time
/// is the median over the repetitions of thread CPU time; the descriptors alone are measured
/// separately. The report's config is left to the caller.
SearchSpeedReport measureSearchSpeed(const BenchObject& object, const cv::Mat& scene, int repetitions,
                                const std::string& method = "6d", int window_px = 40, int clusters = 0);

/// Speed of searching one frame for all `objects` at once, as a camera loop does: one shared 6d
/// scheme (N = 80, trainObjectsShared with `seed`), the frame quantized and its cell histograms
/// built once, the objects' vote matrices on all cores (detectObjectsShared, parallel), against
/// a baseline in the same run: cv::matchTemplate (TM_CCOEFF_NORMED) of every object's training
/// image on the same frame, one after another. Medians of wall time over the repetitions (both
/// cores work, so thread CPU time would not tell). The first search of each is left out.
FrameSpeedReport measureFrameSpeed(const std::vector<BenchObject>& objects, const cv::Mat& frame, int repetitions,
                                   int window_px = 40, uint64_t seed = 1);

}  // namespace apprentice::vision
