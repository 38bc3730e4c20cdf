// Vector quantization by K-means (thesis 4.3.4.1: 50 nine-dimensional posture clusters). The
// clustering itself is OpenCV's cv::kmeans (k-means++ seeding, several attempts); this class
// keeps the centres and maps a vector to its nearest centre's symbol.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

namespace apprentice::learning {

/// K cluster centres in a D-dimensional space; symbol k is centre row k.
class Codebook {
 public:
  /// Takes K x D centres; throws Error when empty or not finite.
  explicit Codebook(Eigen::MatrixXd centres);

  /// K-means on the rows of `data` (samples x D) into k clusters, deterministic for a seed.
  /// Throws Error if k < 1, there are fewer samples than k, or data is not finite.
  static Codebook train(const Eigen::MatrixXd& data, int k, uint64_t seed, int attempts = 3);

  int clusters() const { return static_cast<int>(centres_.rows()); }
  int dimension() const { return static_cast<int>(centres_.cols()); }
  const Eigen::MatrixXd& centres() const { return centres_; }

  /// Index of the nearest centre (Euclidean). Throws Error on a dimension mismatch.
  int quantize(const Eigen::VectorXd& x) const;
  /// quantize() for every row of `samples`.
  std::vector<int> quantizeRows(const Eigen::MatrixXd& samples) const;

 private:
  Eigen::MatrixXd centres_;
};

}  // namespace apprentice::learning
