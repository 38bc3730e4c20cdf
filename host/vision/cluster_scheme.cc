#include "host/vision/cluster_scheme.h"

#include <cmath>
#include <limits>
#include <random>

#include <opencv2/core/hal/intrin.hpp>

#include "host/common/error.h"

namespace apprentice::vision {
namespace {

// Nearest centre and squared distance of each row of X (M x D). Centres are laid out
// structure-of-arrays and padded to the SIMD width, so the loop runs over four centres at a
// time with OpenCV's universal intrinsics (SSE2/NEON) and keeps the running best per lane.
template <int kD>
void nearestT(const float* x, int m, const cv::Mat& centers, std::vector<int>& label,
              std::vector<float>& dist2) {
  const int d = kD > 0 ? kD : centers.cols, n = centers.rows;
  const int n4 = (n + 3) / 4 * 4;
  // |x - c|^2 = |x|^2 + (|c|^2 - 2 x.c): per centre one fused multiply-add per dimension on
  // -2c, starting from |c|^2. Padding centres get a huge |c|^2 so they never win.
  std::vector<float> soa(static_cast<size_t>(d) * n4, 0.0f), c2(n4, 1e30f);
  for (int k = 0; k < n; ++k) {
    c2[k] = 0;
    for (int j = 0; j < d; ++j) {
      const float c = centers.at<float>(k, j);
      soa[static_cast<size_t>(j) * n4 + k] = -2.0f * c;
      c2[k] += c * c;
    }
  }
  label.assign(m, 0);
  dist2.assign(m, 0);
  cv::v_float32x4 xs[16];
  float lane_best[4], lane_idx[4];
  for (int i = 0; i < m; ++i) {
    const float* xi = x + static_cast<size_t>(i) * d;
    float x2 = 0;
    for (int j = 0; j < d; ++j) { xs[j] = cv::v_setall_f32(xi[j]); x2 += xi[j] * xi[j]; }
    cv::v_float32x4 best = cv::v_setall_f32(std::numeric_limits<float>::max());
    cv::v_float32x4 bidx = cv::v_setall_f32(0.0f);
    cv::v_float32x4 idx(0.0f, 1.0f, 2.0f, 3.0f);
    const cv::v_float32x4 four = cv::v_setall_f32(4.0f);
    for (int k = 0; k < n4; k += 4) {
      cv::v_float32x4 acc = cv::v_load(&c2[k]);
      for (int j = 0; j < d; ++j) acc = cv::v_fma(xs[j], cv::v_load(&soa[static_cast<size_t>(j) * n4 + k]), acc);
      const cv::v_float32x4 better = acc < best;
      best = cv::v_select(better, acc, best);
      bidx = cv::v_select(better, idx, bidx);
      idx = idx + four;
    }
    cv::v_store(lane_best, best);
    cv::v_store(lane_idx, bidx);
    int bl = 0;
    for (int l = 1; l < 4; ++l)
      if (lane_best[l] < lane_best[bl] || (lane_best[l] == lane_best[bl] && lane_idx[l] < lane_idx[bl])) bl = l;
    label[i] = static_cast<int>(lane_idx[bl]);
    dist2[i] = std::max(0.0f, lane_best[bl] + x2);
  }
}

void nearest(const float* x, int m, const cv::Mat& centers, std::vector<int>& label,
             std::vector<float>& dist2) {
  // Compile-time dimensions for the descriptor combinations of Table 3.1.
  switch (centers.cols) {
    case 2: return nearestT<2>(x, m, centers, label, dist2);
    case 4: return nearestT<4>(x, m, centers, label, dist2);
    case 5: return nearestT<5>(x, m, centers, label, dist2);
    case 6: return nearestT<6>(x, m, centers, label, dist2);
    case 10: return nearestT<10>(x, m, centers, label, dist2);
    default: return nearestT<0>(x, m, centers, label, dist2);
  }
}

}  // namespace

ClusterScheme::ClusterScheme(cv::Mat centers, std::vector<float> average_distance, double alpha)
    : centers_(std::move(centers)), avg_(std::move(average_distance)), alpha_(alpha) {
  if (centers_.empty() || centers_.type() != CV_32F) throw Error("cluster centres must be a non-empty CV_32F matrix");
  if (static_cast<int>(avg_.size()) != centers_.rows) throw Error("cluster scheme: one average distance per centre needed");
  if (!(alpha_ > 0)) throw Error("cluster scheme: alpha must be > 0");
  if (!centers_.isContinuous()) centers_ = centers_.clone();
}

ClusterScheme ClusterScheme::train(const std::vector<cv::Mat>& descriptors,
                                   const std::vector<cv::Mat>& masks, int clusters, double alpha,
                                   uint64_t seed, int max_samples) {
  if (descriptors.empty()) throw Error("cluster training: no descriptor images");
  if (clusters < 1 || clusters > 1000) throw Error("cluster training: N = " + std::to_string(clusters) + " must be in [1, 1000]");
  if (!(alpha > 0)) throw Error("cluster training: alpha must be > 0");
  const int d = descriptors[0].channels();
  // Gather all masked pixels (M x D).
  std::vector<float> all;
  for (size_t i = 0; i < descriptors.size(); ++i) {
    const cv::Mat& desc = descriptors[i];
    if (desc.depth() != CV_32F || desc.channels() != d) throw Error("cluster training: descriptor images differ in type");
    cv::Mat mask = i < masks.size() ? masks[i] : cv::Mat();
    if (!mask.empty() && (mask.size() != desc.size() || mask.type() != CV_8U))
      throw Error("cluster training: mask must be CV_8U of the image's size");
    for (int y = 0; y < desc.rows; ++y) {
      const float* p = desc.ptr<float>(y);
      const uint8_t* mk = mask.empty() ? nullptr : mask.ptr<uint8_t>(y);
      for (int x = 0; x < desc.cols; ++x)
        if (!mk || mk[x]) all.insert(all.end(), p + x * d, p + (x + 1) * d);
    }
  }
  const int m = static_cast<int>(all.size() / d);
  if (m < clusters)
    throw Error("cluster training: only " + std::to_string(m) + " object pixels for N = " +
                std::to_string(clusters) + " clusters");
  std::mt19937_64 rng(seed);
  cv::Mat samples;
  if (m > max_samples) {
    samples.create(max_samples, d, CV_32F);
    std::uniform_int_distribution<int> pick(0, m - 1);
    for (int i = 0; i < max_samples; ++i) std::copy_n(&all[static_cast<size_t>(pick(rng)) * d], d, samples.ptr<float>(i));
  } else {
    samples = cv::Mat(m, d, CV_32F, all.data()).clone();
  }
  // Random initial centres; OpenCV's K-means relocates an empty cluster next to the farthest
  // points, close to the thesis's rule of moving it beside the cluster of largest distance.
  cv::setRNGSeed(static_cast<int>(seed & 0x7fffffff));
  cv::Mat labels, centers;
  cv::kmeans(samples, clusters, labels,
             cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.05), 1,
             cv::KMEANS_RANDOM_CENTERS, centers);
  centers.convertTo(centers, CV_32F);
  std::vector<int> lab;
  std::vector<float> d2;
  nearest(all.data(), m, centers, lab, d2);
  std::vector<double> sum(clusters, 0.0);
  std::vector<int> count(clusters, 0);
  for (int i = 0; i < m; ++i) { sum[lab[i]] += std::sqrt(d2[i]); ++count[lab[i]]; }
  std::vector<float> avg(clusters);
  for (int k = 0; k < clusters; ++k)
    // A centre without members keeps a tiny radius so it captures only its own spot.
    avg[k] = count[k] ? static_cast<float>(std::max(sum[k] / count[k], 0.5)) : 0.5f;
  return ClusterScheme(centers, avg, alpha);
}

cv::Mat ClusterScheme::quantize(const cv::Mat& descriptors, const cv::Mat& mask) const {
  if (centers_.empty()) throw Error("quantize: empty cluster scheme");
  if (descriptors.depth() != CV_32F || descriptors.channels() != dims())
    throw Error("quantize: descriptor image has " + std::to_string(descriptors.channels()) +
                " channels, the cluster scheme " + std::to_string(dims()));
  if (!mask.empty() && (mask.size() != descriptors.size() || mask.type() != CV_8U))
    throw Error("quantize: mask must be CV_8U of the image's size");
  cv::Mat cont = descriptors.isContinuous() ? descriptors : descriptors.clone();
  const int m = cont.rows * cont.cols;
  std::vector<int> lab;
  std::vector<float> d2;
  nearest(cont.ptr<float>(), m, centers_, lab, d2);
  cv::Mat out(cont.size(), CV_16S);
  std::vector<float> r2(avg_.size());
  for (size_t k = 0; k < avg_.size(); ++k) r2[k] = static_cast<float>(alpha_ * avg_[k] * alpha_ * avg_[k]);
  int16_t* o = out.ptr<int16_t>();
  for (int i = 0; i < m; ++i) o[i] = d2[i] > r2[lab[i]] ? kBackgroundLabel : static_cast<int16_t>(lab[i]);
  if (!mask.empty()) out.setTo(kBackgroundLabel, mask == 0);
  return out;
}

void ClusterScheme::toProto(ClusterCentres* p) const {
  p->Clear();
  p->set_dims(dims());
  p->set_clusters(clusters());
  p->set_alpha(alpha_);
  for (int k = 0; k < centers_.rows; ++k)
    for (int j = 0; j < centers_.cols; ++j) p->add_centers(centers_.at<float>(k, j));
  for (float a : avg_) p->add_average_distance(a);
}

ClusterScheme ClusterScheme::fromProto(const ClusterCentres& p) {
  const int n = static_cast<int>(p.clusters()), d = static_cast<int>(p.dims());
  if (n < 1 || n > 1000) throw Error("model clusters.clusters = " + std::to_string(n) + " out of [1, 1000]");
  if (d < 1 || d > 16) throw Error("model clusters.dims = " + std::to_string(d) + " out of [1, 16]");
  if (p.centers_size() != n * d)
    throw Error("model clusters.centers has " + std::to_string(p.centers_size()) + " values, expected " + std::to_string(n * d));
  if (p.average_distance_size() != n) throw Error("model clusters.average_distance has wrong length");
  if (!(p.alpha() > 0) || p.alpha() > 100) throw Error("model clusters.alpha must be in (0, 100]");
  cv::Mat c(n, d, CV_32F);
  for (int i = 0; i < n * d; ++i) {
    if (!std::isfinite(p.centers(i))) throw Error("model clusters.centers has a non-finite value");
    c.ptr<float>()[i] = p.centers(i);
  }
  std::vector<float> avg(p.average_distance().begin(), p.average_distance().end());
  for (float a : avg) if (!(a >= 0) || !std::isfinite(a)) throw Error("model clusters.average_distance has a bad value");
  return ClusterScheme(c, avg, p.alpha());
}

}  // namespace apprentice::vision
