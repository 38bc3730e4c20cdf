#include "host/vision/cluster_scheme.h"

#include <cmath>
#include <limits>
#include <random>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/core/utility.hpp>
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "common/error.h"

namespace apprentice::vision {
namespace {

// Centres of an N x D matrix laid out structure-of-arrays for the nearest-centre kernels,
// padded to a multiple of `lanes`: soa[j * n_pad + k] = -2 c_kj, c2[k] = |c_k|^2; padding
// centres get |c|^2 = 1e30 so they never win.
struct SoaCentres {
  int n_pad = 0;
  std::vector<float> soa, c2;
  SoaCentres(const cv::Mat& centers, int lanes) {
    const int d = centers.cols, n = centers.rows;
    n_pad = (n + lanes - 1) / lanes * lanes;
    soa.assign(static_cast<size_t>(d) * n_pad, 0.0f);
    c2.assign(n_pad, 1e30f);
    for (int k = 0; k < n; ++k) {
      c2[k] = 0;
      for (int j = 0; j < d; ++j) {
        const float c = centers.at<float>(k, j);
        soa[static_cast<size_t>(j) * n_pad + k] = -2.0f * c;
        c2[k] += c * c;
      }
    }
  }
};

// |x|^2 in the order every kernel uses, so all of them give bit-identical distances.
inline float squaredNorm(const float* x, int d) {
  float x2 = 0;
  for (int j = 0; j < d; ++j) x2 += x[j] * x[j];
  return x2;
}

// Picks the best lane: the smallest partial distance, ties to the smallest centre index (the
// global argmin with ties to the first centre, whatever the vector width).
template <int kLanes, typename Idx>
inline void bestLane(const float* lane_best, const Idx* lane_idx, float x2, int& label, float& dist2) {
  int bl = 0;
  for (int l = 1; l < kLanes; ++l)
    if (lane_best[l] < lane_best[bl] || (lane_best[l] == lane_best[bl] && lane_idx[l] < lane_idx[bl])) bl = l;
  label = static_cast<int>(lane_idx[bl]);
  dist2 = std::max(0.0f, lane_best[bl] + x2);
}

// Nearest centre and squared distance of each row of X (M x D), |x - c|^2 = |x|^2 + (|c|^2 -
// 2 x.c): per centre a multiply and an add per dimension on -2c, starting from |c|^2 (no
// fused multiply-add, so every vector width rounds alike; the file compiles with
// -ffp-contract=off). Portable version: OpenCV's universal intrinsics, four centres a step.
template <int kD>
void nearestSse(const float* x, int m, const cv::Mat& centers, int* label, float* dist2) {
  const int d = kD > 0 ? kD : centers.cols;
  const SoaCentres c(centers, 4);
  const int n4 = c.n_pad;
  cv::v_float32x4 xs[16];
  float lane_best[4], lane_idx[4];
  int i = 0;
  // Two pixels a step when the dimension is known: two independent compare-select chains,
  // the centre loads shared (about 20 % faster than one; four were no faster than two).
  if (kD > 0) {
    constexpr int kP = 2;
    cv::v_float32x4 ps[kP][kD > 0 ? kD : 1];
    float pb[kP][4], pi[kP][4];
    for (; i + kP <= m; i += kP) {
      const float* xi = x + static_cast<size_t>(i) * d;
      for (int q = 0; q < kP; ++q)
        for (int j = 0; j < d; ++j) ps[q][j] = cv::v_setall_f32(xi[q * d + j]);
      cv::v_float32x4 best[kP], bidx[kP];
      for (int q = 0; q < kP; ++q) { best[q] = cv::v_setall_f32(std::numeric_limits<float>::max()); bidx[q] = cv::v_setall_f32(0.0f); }
      cv::v_float32x4 idx(0.0f, 1.0f, 2.0f, 3.0f);
      const cv::v_float32x4 four = cv::v_setall_f32(4.0f);
      for (int k = 0; k < n4; k += 4) {
        const cv::v_float32x4 c2 = cv::v_load(&c.c2[k]);
        cv::v_float32x4 acc[kP];
        for (int q = 0; q < kP; ++q) acc[q] = c2;
        for (int j = 0; j < d; ++j) {
          const cv::v_float32x4 cj = cv::v_load(&c.soa[static_cast<size_t>(j) * n4 + k]);
          for (int q = 0; q < kP; ++q) acc[q] = acc[q] + ps[q][j] * cj;
        }
        for (int q = 0; q < kP; ++q) {
          const cv::v_float32x4 better = acc[q] < best[q];
          best[q] = cv::v_select(better, acc[q], best[q]);
          bidx[q] = cv::v_select(better, idx, bidx[q]);
        }
        idx = idx + four;
      }
      for (int q = 0; q < kP; ++q) {
        cv::v_store(pb[q], best[q]);
        cv::v_store(pi[q], bidx[q]);
        bestLane<4>(pb[q], pi[q], squaredNorm(xi + q * d, d), label[i + q], dist2[i + q]);
      }
    }
  }
  for (; i < m; ++i) {
    const float* xi = x + static_cast<size_t>(i) * d;
    for (int j = 0; j < d; ++j) xs[j] = cv::v_setall_f32(xi[j]);
    cv::v_float32x4 best = cv::v_setall_f32(std::numeric_limits<float>::max());
    cv::v_float32x4 bidx = cv::v_setall_f32(0.0f);
    cv::v_float32x4 idx(0.0f, 1.0f, 2.0f, 3.0f);
    const cv::v_float32x4 four = cv::v_setall_f32(4.0f);
    for (int k = 0; k < n4; k += 4) {
      cv::v_float32x4 acc = cv::v_load(&c.c2[k]);
      for (int j = 0; j < d; ++j) acc = acc + xs[j] * cv::v_load(&c.soa[static_cast<size_t>(j) * n4 + k]);
      const cv::v_float32x4 better = acc < best;
      best = cv::v_select(better, acc, best);
      bidx = cv::v_select(better, idx, bidx);
      idx = idx + four;
    }
    cv::v_store(lane_best, best);
    cv::v_store(lane_idx, bidx);
    bestLane<4>(lane_best, lane_idx, squaredNorm(xi, d), label[i], dist2[i]);
  }
}

// The x86 kernels run across pixels instead of centres: a vector holds one descriptor
// dimension of 8 (AVX2) or 16 (AVX-512) pixels, and the loop goes over the centres in order,
// keeping per pixel the first smallest partial distance. Every partial distance is the same
// sum in the same order as in nearestSse, so the labels and distances are bit-identical.
// Centres row-major: m2c[k * d + j] = -2 c_kj, c2[k] = |c_k|^2.
struct RowCentres {
  std::vector<float> m2c, c2;
  explicit RowCentres(const cv::Mat& centers) {
    const int d = centers.cols, n = centers.rows;
    m2c.resize(static_cast<size_t>(n) * d);
    c2.assign(n, 0.0f);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < d; ++j) {
        const float c = centers.at<float>(k, j);
        m2c[static_cast<size_t>(k) * d + j] = -2.0f * c;
        c2[k] += c * c;
      }
  }
};

// Copies `count` (<= kLanes) pixels of D dimensions into planes[j * kLanes + lane], zero padded.
template <int kLanes>
inline void transposeBlock(const float* x, int count, int d, float* planes) {
  for (int j = 0; j < d; ++j)
    for (int l = 0; l < kLanes; ++l) planes[j * kLanes + l] = l < count ? x[static_cast<size_t>(l) * d + j] : 0.0f;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define APPRENTICE_VISION_X86_KERNELS 1
template <int kD>
__attribute__((target("avx2"))) void nearestAvx2(const float* x, int m, const cv::Mat& centers, int* label,
                                                 float* dist2) {
  const int d = kD > 0 ? kD : centers.cols, n = centers.rows;
  const RowCentres c(centers);
  alignas(32) float planes[16 * 8], out_d[8];
  alignas(32) int32_t out_l[8];
  __m256 xs[16];
  for (int i0 = 0; i0 < m; i0 += 8) {
    const int count = std::min(8, m - i0);
    transposeBlock<8>(x + static_cast<size_t>(i0) * d, count, d, planes);
    for (int j = 0; j < d; ++j) xs[j] = _mm256_load_ps(planes + j * 8);
    __m256 best = _mm256_set1_ps(std::numeric_limits<float>::max());
    __m256 bidx = _mm256_setzero_ps();
    const float* mc = c.m2c.data();
    for (int k = 0; k < n; ++k, mc += d) {
      __m256 acc = _mm256_set1_ps(c.c2[k]);
      for (int j = 0; j < d; ++j) acc = _mm256_add_ps(acc, _mm256_mul_ps(xs[j], _mm256_set1_ps(mc[j])));
      const __m256 better = _mm256_cmp_ps(acc, best, _CMP_LT_OQ);
      best = _mm256_blendv_ps(best, acc, better);
      bidx = _mm256_blendv_ps(bidx, _mm256_set1_ps(static_cast<float>(k)), better);
    }
    __m256 x2 = _mm256_mul_ps(xs[0], xs[0]);
    for (int j = 1; j < d; ++j) x2 = _mm256_add_ps(x2, _mm256_mul_ps(xs[j], xs[j]));
    _mm256_store_ps(out_d, _mm256_max_ps(_mm256_setzero_ps(), _mm256_add_ps(best, x2)));
    _mm256_store_si256(reinterpret_cast<__m256i*>(out_l), _mm256_cvttps_epi32(bidx));
    for (int l = 0; l < count; ++l) { label[i0 + l] = out_l[l]; dist2[i0 + l] = out_d[l]; }
  }
}

template <int kD>
__attribute__((target("avx512f"))) void nearestAvx512(const float* x, int m, const cv::Mat& centers, int* label,
                                                      float* dist2) {
  const int d = kD > 0 ? kD : centers.cols, n = centers.rows;
  const RowCentres c(centers);
  alignas(64) float planes[16 * 16], out_d[16];
  alignas(64) int32_t out_l[16];
  __m512 xs[16];
  for (int i0 = 0; i0 < m; i0 += 16) {
    const int count = std::min(16, m - i0);
    transposeBlock<16>(x + static_cast<size_t>(i0) * d, count, d, planes);
    for (int j = 0; j < d; ++j) xs[j] = _mm512_load_ps(planes + j * 16);
    __m512 best = _mm512_set1_ps(std::numeric_limits<float>::max());
    __m512i bidx = _mm512_setzero_si512();
    const float* mc = c.m2c.data();
    for (int k = 0; k < n; ++k, mc += d) {
      __m512 acc = _mm512_set1_ps(c.c2[k]);
      for (int j = 0; j < d; ++j) acc = _mm512_add_ps(acc, _mm512_mul_ps(xs[j], _mm512_set1_ps(mc[j])));
      const __mmask16 better = _mm512_cmp_ps_mask(acc, best, _CMP_LT_OQ);
      best = _mm512_mask_blend_ps(better, best, acc);
      bidx = _mm512_mask_blend_epi32(better, bidx, _mm512_set1_epi32(k));
    }
    __m512 x2 = _mm512_mul_ps(xs[0], xs[0]);
    for (int j = 1; j < d; ++j) x2 = _mm512_add_ps(x2, _mm512_mul_ps(xs[j], xs[j]));
    _mm512_store_ps(out_d, _mm512_add_ps(best, x2));
    _mm512_store_si512(out_l, bidx);
    // std::max here, not _mm512_max_ps (GCC 12 warns falsely about its undefined source).
    for (int l = 0; l < count; ++l) { label[i0 + l] = out_l[l]; dist2[i0 + l] = std::max(0.0f, out_d[l]); }
  }
}
#endif

template <int kD>
void nearestAt(const float* x, int m, const cv::Mat& centers, int level, int* label, float* dist2) {
#ifdef APPRENTICE_VISION_X86_KERNELS
  if (level >= 2) return nearestAvx512<kD>(x, m, centers, label, dist2);
  if (level >= 1) return nearestAvx2<kD>(x, m, centers, label, dist2);
#endif
  // 128-bit: across centres (across pixels was slower here: SSE2 has no blend instruction).
  nearestSse<kD>(x, m, centers, label, dist2);
}

void nearestInto(const float* x, int m, const cv::Mat& centers, int level, int* label, float* dist2) {
  // Compile-time dimensions for the descriptor combinations of Table 3.1.
  switch (centers.cols) {
    case 2: return nearestAt<2>(x, m, centers, level, label, dist2);
    case 4: return nearestAt<4>(x, m, centers, level, label, dist2);
    case 5: return nearestAt<5>(x, m, centers, level, label, dist2);
    case 6: return nearestAt<6>(x, m, centers, level, label, dist2);
    case 10: return nearestAt<10>(x, m, centers, level, label, dist2);
    default: return nearestAt<0>(x, m, centers, level, label, dist2);
  }
}

/// The nearest centre of each of the m points x (m x D, row-major); with parallel, stripes of
/// points on all cores (the same results).
void nearest(const float* x, int m, const cv::Mat& centers, int level, std::vector<int>& label,
             std::vector<float>& dist2, bool parallel = false) {
  label.assign(m, 0);
  dist2.assign(m, 0.0f);
  if (centers.cols > 16) throw Error("nearest centre: more than 16 dimensions");
  if (!parallel) return nearestInto(x, m, centers, level, label.data(), dist2.data());
  const int d = centers.cols;
  cv::parallel_for_(cv::Range(0, m), [&](const cv::Range& r) {
    nearestInto(x + static_cast<size_t>(r.start) * d, r.end - r.start, centers, level, label.data() + r.start,
                dist2.data() + r.start);
  }, 16);
}

}  // namespace

namespace detail {
int nearestCentreSimdLevel() {
#ifdef APPRENTICE_VISION_X86_KERNELS
  static const int level = __builtin_cpu_supports("avx512f") ? 2 : __builtin_cpu_supports("avx2") ? 1 : 0;
  return level;
#else
  return 0;
#endif
}

namespace {
int g_search_level = -1;  // -1 = the widest
}  // namespace

void setSearchSimdLevel(int level) {
  if (level < -1 || level > nearestCentreSimdLevel())
    throw Error(std::string("SIMD level ") + std::to_string(level) + " is not supported by this CPU (widest: " +
                simdLevelName(nearestCentreSimdLevel()) + ")");
  g_search_level = level;
}

int searchSimdLevel() { return g_search_level < 0 ? nearestCentreSimdLevel() : g_search_level; }

const char* simdLevelName(int level) {
#ifdef APPRENTICE_VISION_X86_KERNELS
  return level >= 2 ? "avx512" : level == 1 ? "avx2" : "sse2";
#else
  return level > 0 ? "unknown" : "128-bit";
#endif
}

void nearestCentres(const cv::Mat& x, const cv::Mat& centers, int simd_level, std::vector<int>& label,
                    std::vector<float>& dist2) {
  if (x.type() != CV_32F || centers.type() != CV_32F || x.cols != centers.cols || centers.empty())
    throw Error("nearest centres: X and the centres must be CV_32F with the same columns");
  if (simd_level < 0 || simd_level > nearestCentreSimdLevel())
    throw Error("nearest centres: SIMD level " + std::to_string(simd_level) + " not supported here");
  cv::Mat xc = x.isContinuous() ? x : x.clone();
  cv::Mat cc = centers.isContinuous() ? centers : centers.clone();
  nearest(xc.ptr<float>(), xc.rows, cc, simd_level, label, dist2);
}
}  // namespace detail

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
  nearest(all.data(), m, centers, detail::searchSimdLevel(), lab, d2);
  std::vector<double> sum(clusters, 0.0);
  std::vector<int> count(clusters, 0);
  for (int i = 0; i < m; ++i) { sum[lab[i]] += std::sqrt(d2[i]); ++count[lab[i]]; }
  std::vector<float> avg(clusters);
  for (int k = 0; k < clusters; ++k)
    // A centre without members keeps a tiny radius so it captures only its own spot.
    avg[k] = count[k] ? static_cast<float>(std::max(sum[k] / count[k], 0.5)) : 0.5f;
  return ClusterScheme(centers, avg, alpha);
}

cv::Mat ClusterScheme::quantize(const cv::Mat& descriptors, const cv::Mat& mask, bool parallel) const {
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
  nearest(cont.ptr<float>(), m, centers_, detail::searchSimdLevel(), lab, d2, parallel);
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
