// Appearance-based rotation estimation (thesis 3.6): the segmented object's histogram matched
// against labelled training views, the match values smoothed by a Gaussian over the view
// angle (eqs. 3.4, 3.5), with orientation-separated pixel-pair bins so mirrored views differ
// (fig. 3.14), distance-0 pairs excluded, and the confidence of eq. 3.10.
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "host/vision/cluster_scheme.h"
#include "host/vision/descriptors.h"

namespace apprentice::vision {

/// Ordered pair counts (a at p, b at p + o) of offsets 0 < |o| <= d_max in the half plane
/// dy > 0 or (dy == 0, dx > 0), split by the pair's orientation: bin class 0 for dx >= 0,
/// class 1 for dx < 0. 2 N^2 bins, normalized to sum 1 (zero when there are no pairs).
std::vector<float> orientedCooccurrenceHistogram(const cv::Mat& labels, int clusters, int d_max_px);

struct LabelledView {
  cv::Mat image;        ///< 8-bit BGR (or gray with a gray spec)
  cv::Mat mask;         ///< CV_8U object mask, empty = whole image
  double angle_deg = 0; ///< rotation about the vertical axis
};

struct RotationParams {
  int clusters = 50;         ///< N (3.6.3: 50 for the rice package)
  int d_max_px = 10;
  double sigma_deg = 5.0;    ///< Gaussian width of eq. 3.5 (0 = winner takes all)
  double alpha = 1.5;
  double step_deg = 1.0;     ///< resolution of the P(beta) grid
  uint64_t seed = 1;
};

struct RotationEstimate {
  double angle_deg = 0;              ///< argmax of P(beta), in [-180, 180)
  double confidence = 0;             ///< eq. 3.10 (large = unambiguous)
  std::vector<double> match;         ///< mu_i per training view (eq. 3.1)
  std::vector<double> likelihood;    ///< P(beta) on the grid beta = -180 + k * step
};

class RotationEstimator {
 public:
  /// One shared cluster scheme over all views, then each view's oriented histogram. Throws
  /// Error on no views or unusable images.
  static RotationEstimator train(const std::vector<LabelledView>& views, const DescriptorSpec& spec,
                                 const RotationParams& params = {});
  /// Estimates the rotation of the object in `image` (within `mask` when given).
  RotationEstimate estimate(const cv::Mat& image, const cv::Mat& mask = cv::Mat()) const;
  size_t views() const { return angles_.size(); }

 private:
  DescriptorSpec spec_;
  RotationParams params_;
  ClusterScheme scheme_;
  std::vector<double> angles_;
  std::vector<std::vector<float>> hists_;
};

}  // namespace apprentice::vision
