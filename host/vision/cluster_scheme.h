// Image quantization (thesis 3.3.2, 3.4.2): K-means cluster centres in descriptor space; a
// pixel farther than alpha * d_avg from its nearest centre is background.
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "proto/vision.pb.h"

namespace apprentice::vision {

/// Label of a background pixel in a quantized image.
constexpr int16_t kBackgroundLabel = -1;

/// N cluster centres of dimension D with the average member distance of each (found during
/// training). Description only; quantize() is const and thread-compatible.
class ClusterScheme {
 public:
  ClusterScheme() = default;

  /// Runs K-means with `clusters` centres on the pixels of `descriptors` (CV_32FC(D)) where
  /// `mask` (CV_8U, same size; empty = all) is non-zero. Several descriptor images may be
  /// given (a shared scheme over many objects). At most `max_samples` pixels feed K-means
  /// (drawn with `seed`); d_avg is then measured over all masked pixels. alpha = 1.5 captures
  /// most of the training data (3.3.2). Throws Error on fewer pixels than clusters.
  static ClusterScheme train(const std::vector<cv::Mat>& descriptors,
                             const std::vector<cv::Mat>& masks, int clusters, double alpha,
                             uint64_t seed, int max_samples = 20000);

  /// Builds a scheme from given centres (N x D, CV_32F) and average distances (N).
  ClusterScheme(cv::Mat centers, std::vector<float> average_distance, double alpha);

  /// Quantizes a CV_32FC(D) descriptor image to CV_16S labels in [0, N) or kBackgroundLabel
  /// when d > alpha * d_avg of the nearest centre. Pixels where `mask` is zero are background.
  /// With parallel, stripes of pixels on all cores (OpenCV's thread pool; the same labels).
  cv::Mat quantize(const cv::Mat& descriptors, const cv::Mat& mask = cv::Mat(), bool parallel = false) const;

  int clusters() const { return centers_.rows; }
  int dims() const { return centers_.cols; }
  double alpha() const { return alpha_; }
  /// Centres, N x D CV_32F, descriptor units [0, 255].
  const cv::Mat& centers() const { return centers_; }
  /// d_avg of each centre, descriptor units.
  const std::vector<float>& averageDistance() const { return avg_; }

  void toProto(ClusterCentres* p) const;
  /// Throws Error naming the field when the stored scheme is inconsistent.
  static ClusterScheme fromProto(const ClusterCentres& p);

 private:
  cv::Mat centers_;
  std::vector<float> avg_;
  double alpha_ = 1.5;
};

namespace detail {
/// The widest nearest-centre kernel this CPU runs: 0 = 128-bit (SSE2/NEON), 1 = AVX2,
/// 2 = AVX-512. All give bit-identical labels and distances.
int nearestCentreSimdLevel();
/// The vector width the search kernels use (quantize() and train(), and the vote kernels of
/// computeObjectVoteMatrix): the widest by default (-1); a lower level may be chosen to
/// measure what a CPU without the wider kernels would take (vision bench --simd). Results
/// do not depend on it. Not thread-safe against a concurrent search. Throws Error on a level
/// above nearestCentreSimdLevel().
void setSearchSimdLevel(int level);
int searchSimdLevel();
/// "sse2", "avx2" or "avx512" (on non-x86, level 0 is "128-bit").
const char* simdLevelName(int level);
/// Nearest centre (ties to the lower index) and squared distance of each row of x (M x D,
/// CV_32F) with the kernel of `simd_level` (<= nearestCentreSimdLevel()); for tests.
void nearestCentres(const cv::Mat& x, const cv::Mat& centers, int simd_level, std::vector<int>& label,
                    std::vector<float>& dist2);
}  // namespace detail

}  // namespace apprentice::vision
