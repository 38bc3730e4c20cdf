#include "host/learning/codebook.h"

#include <string>

#include <opencv2/core.hpp>

#include "common/error.h"

namespace apprentice::learning {

Codebook::Codebook(Eigen::MatrixXd centres) : centres_(std::move(centres)) {
  if (centres_.rows() == 0 || centres_.cols() == 0) throw Error("codebook has no centres");
  if (!centres_.allFinite()) throw Error("codebook centres are not all finite");
}

Codebook Codebook::train(const Eigen::MatrixXd& data, int k, uint64_t seed, int attempts) {
  if (k < 1) throw Error("K-means needs k >= 1, got " + std::to_string(k));
  if (data.rows() < k)
    throw Error("K-means into " + std::to_string(k) + " clusters needs at least that many " +
                "samples, got " + std::to_string(data.rows()));
  if (data.cols() == 0) throw Error("K-means on zero-dimensional data");
  if (!data.allFinite()) throw Error("K-means data contains NaN or infinity");
  if (attempts < 1) throw Error("K-means attempts must be >= 1");
  cv::Mat samples(static_cast<int>(data.rows()), static_cast<int>(data.cols()), CV_32F);
  for (int r = 0; r < samples.rows; ++r)
    for (int c = 0; c < samples.cols; ++c) samples.at<float>(r, c) = static_cast<float>(data(r, c));
  cv::Mat labels, centres;
  // cv::kmeans draws from the thread's RNG: seed it so a training run is reproducible.
  cv::theRNG().state = seed == 0 ? 0x9E3779B97F4A7C15ull : seed;
  cv::kmeans(samples, k, labels,
             cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-6),
             attempts, cv::KMEANS_PP_CENTERS, centres);
  Eigen::MatrixXd out(k, data.cols());
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < centres.cols; ++c) out(r, c) = centres.at<float>(r, c);
  return Codebook(out);
}

int Codebook::quantize(const Eigen::VectorXd& x) const {
  if (x.size() != centres_.cols())
    throw Error("vector of dimension " + std::to_string(x.size()) + " for a codebook of " +
                "dimension " + std::to_string(centres_.cols()));
  Eigen::Index best;
  (centres_.rowwise() - x.transpose()).rowwise().squaredNorm().minCoeff(&best);
  return static_cast<int>(best);
}

std::vector<int> Codebook::quantizeRows(const Eigen::MatrixXd& samples) const {
  std::vector<int> out;
  out.reserve(static_cast<size_t>(samples.rows()));
  for (Eigen::Index r = 0; r < samples.rows(); ++r) out.push_back(quantize(samples.row(r).transpose()));
  return out;
}

}  // namespace apprentice::learning
