#include "host/vision/detector.h"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/core/ocl.hpp>

#include "common/error.h"
#include "host/vision/cluster_scheme.h"

namespace apprentice::vision {
namespace {

double vote(const std::vector<float>& obj, const float* win, double total, Similarity s) {
  if (total <= 0) return 0.0;
  const float inv = static_cast<float>(1.0 / total);
  const size_t n = obj.size();
  double acc = 0;
  if (s == Similarity::kIntersection) {
    for (size_t i = 0; i < n; ++i) acc += std::min(obj[i], win[i] * inv);  // eq. 3.1
    return acc;
  }
  for (size_t i = 0; i < n; ++i) {
    const double w = win[i] * inv, den = obj[i] + w;
    if (den > 0) acc += (obj[i] - w) * (obj[i] - w) / den;  // eq. 3.2
  }
  return 1.0 - acc / 2.0;
}

}  // namespace

VoteMatrix computeVoteMatrix(const CellHistograms& cells, const std::vector<float>& obj,
                             const DetectionParams& p, cv::Size image_size) {
  if (p.window_px < 1 || p.stride_px < 1) throw Error("detection: window and stride must be >= 1 px");
  if (cells.cell_px != p.stride_px || p.window_px % p.stride_px != 0)
    throw Error("detection: the window (" + std::to_string(p.window_px) + " px) must be a multiple of the stride (" +
                std::to_string(p.stride_px) + " px)");
  if (static_cast<int>(obj.size()) != cells.bins) throw Error("detection: object histogram has the wrong number of bins");
  const int k = p.window_px / p.stride_px;
  VoteMatrix vm;
  vm.stride_px = p.stride_px;
  vm.window_px = p.window_px;
  // Only bins where the object has pairs can add to eq. 3.1; for eq. 3.2 the other bins add
  // their whole window frequency, i.e. 1 - (window frequency on the object's bins). So a
  // window needs its total and its counts on the object's non-zero bins only.
  std::vector<int> nz;
  std::vector<float> objv;
  for (int b = 0; b < cells.bins; ++b)
    if (obj[b] > 0) { nz.push_back(b); objv.push_back(obj[b]); }
  // Cell totals: kept by computeCellHistograms, else summed here.
  std::vector<double> cell_total = cells.totals;
  if (cell_total.size() != static_cast<size_t>(cells.rows) * cells.cols) {
    cell_total.assign(static_cast<size_t>(cells.rows) * cells.cols, 0.0);
    for (int r = 0; r < cells.rows; ++r)
      for (int c = 0; c < cells.cols; ++c) {
        const float* h = cells.cell(r, c);
        double t = 0;
        for (int b = 0; b < cells.bins; ++b) t += h[b];
        cell_total[static_cast<size_t>(r) * cells.cols + c] = t;
      }
  }
  // Windows that fit the image; an image smaller than one window gets a single window.
  const int rows = std::max(1, cells.rows - k + 1), cols = std::max(1, cells.cols - k + 1);
  vm.votes = cv::Mat(rows, cols, CV_32F, cv::Scalar(0));
  std::vector<float> win(nz.size());
  const size_t m = nz.size();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      std::fill(win.begin(), win.end(), 0.0f);
      double total = 0;
      for (int dr = 0; dr < k && r + dr < cells.rows; ++dr)
        for (int dc = 0; dc < k && c + dc < cells.cols; ++dc) {
          const float* h = cells.cell(r + dr, c + dc);
          for (size_t i = 0; i < m; ++i) win[i] += h[nz[i]];
          total += cell_total[static_cast<size_t>(r + dr) * cells.cols + c + dc];
        }
      double v = 0;
      if (total > 0) {
        const float inv = static_cast<float>(1.0 / total);
        if (p.similarity == Similarity::kIntersection) {
          for (size_t i = 0; i < m; ++i) v += std::min(objv[i], win[i] * inv);  // eq. 3.1
        } else {
          double acc = 0, on = 0;
          for (size_t i = 0; i < m; ++i) {
            const double w = win[i] * inv, o = objv[i];
            on += w;
            acc += (o - w) * (o - w) / (o + w);  // eq. 3.2, bins the object has
          }
          acc += std::max(0.0, 1.0 - on);  // bins it has not: (0 - w)^2 / w = w
          v = 1.0 - acc / 2.0;
        }
      }
      vm.votes.at<float>(r, c) = static_cast<float>(v);
    }
  (void)image_size;
  return vm;
}

namespace {

// Eq. 3.1 on the object's bins: sum_i min(o_i, w_i / total). Four partial sums so the loop
// vectorizes.
double intersectionVote(const float* objv, const float* win, size_t m, double total) {
  if (total <= 0) return 0.0;
  const float inv = static_cast<float>(1.0 / total);
  double a0 = 0, a1 = 0, a2 = 0, a3 = 0;
  size_t i = 0;
  for (; i + 4 <= m; i += 4) {
    a0 += std::min(objv[i], win[i] * inv);
    a1 += std::min(objv[i + 1], win[i + 1] * inv);
    a2 += std::min(objv[i + 2], win[i + 2] * inv);
    a3 += std::min(objv[i + 3], win[i + 3] * inv);
  }
  for (; i < m; ++i) a0 += std::min(objv[i], win[i] * inv);
  return (a0 + a1) + (a2 + a3);
}

// Eq. 3.2 as a vote, 1 - chi^2 / 2; bins the object has not add their window frequency.
double chiSquareVote(const float* objv, const float* win, size_t m, double total) {
  if (total <= 0) return 0.0;
  const float inv = static_cast<float>(1.0 / total);
  double acc = 0, on = 0;
  for (size_t i = 0; i < m; ++i) {
    const double w = win[i] * inv, o = objv[i];
    on += w;
    acc += (o - w) * (o - w) / (o + w);
  }
  acc += std::max(0.0, 1.0 - on);
  return 1.0 - acc / 2.0;
}

// Eq. 3.1 for a window of four cells (the 50 % overlap case): w_i = a_i + b_i + c_i + d_i,
// summed on the fly. The cell counts are integers, so w_i and w_i / total are exactly those
// of intersectionVote; only the order of the double sum differs.
double intersectionVote4Generic(const float* objv, const float* const* q, size_t m, double total) {
  if (total <= 0) return 0.0;
  const float inv = static_cast<float>(1.0 / total);
  const float *a = q[0], *b = q[1], *c = q[2], *d = q[3];
  double a0 = 0, a1 = 0;
  size_t i = 0;
#if CV_SIMD128_64F
  // 128-bit universal intrinsics (SSE2, NEON): four bins a step, two double accumulators.
  {
    const cv::v_float32x4 vinv = cv::v_setall_f32(inv);
    cv::v_float64x2 s0 = cv::v_setzero_f64(), s1 = cv::v_setzero_f64();
    for (; i + 4 <= m; i += 4) {
      const cv::v_float32x4 w = (cv::v_load(a + i) + cv::v_load(b + i)) + (cv::v_load(c + i) + cv::v_load(d + i));
      const cv::v_float32x4 t = cv::v_min(cv::v_load(objv + i), w * vinv);
      s0 = s0 + cv::v_cvt_f64(t);
      s1 = s1 + cv::v_cvt_f64_high(t);
    }
    double lanes[2];
    cv::v_store(lanes, s0 + s1);
    a0 = lanes[0];
    a1 = lanes[1];
  }
#endif
  for (; i + 2 <= m; i += 2) {
    a0 += std::min(objv[i], ((a[i] + b[i]) + (c[i] + d[i])) * inv);
    a1 += std::min(objv[i + 1], ((a[i + 1] + b[i + 1]) + (c[i + 1] + d[i + 1])) * inv);
  }
  for (; i < m; ++i) a0 += std::min(objv[i], ((a[i] + b[i]) + (c[i] + d[i])) * inv);
  return a0 + a1;
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) double intersectionVote4Avx2(const float* objv, const float* const* q, size_t m,
                                                             double total) {
  if (total <= 0) return 0.0;
  const float inv = static_cast<float>(1.0 / total);
  const float *a = q[0], *b = q[1], *c = q[2], *d = q[3];
  const __m256 vinv = _mm256_set1_ps(inv);
  __m256d s0 = _mm256_setzero_pd(), s1 = _mm256_setzero_pd();
  size_t i = 0;
  for (; i + 8 <= m; i += 8) {
    const __m256 w = _mm256_add_ps(_mm256_add_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i)),
                                   _mm256_add_ps(_mm256_loadu_ps(c + i), _mm256_loadu_ps(d + i)));
    const __m256 t = _mm256_min_ps(_mm256_loadu_ps(objv + i), _mm256_mul_ps(w, vinv));
    s0 = _mm256_add_pd(s0, _mm256_cvtps_pd(_mm256_castps256_ps128(t)));
    s1 = _mm256_add_pd(s1, _mm256_cvtps_pd(_mm256_extractf128_ps(t, 1)));
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, _mm256_add_pd(s0, s1));
  double acc = (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
  for (; i < m; ++i) acc += std::min(objv[i], ((a[i] + b[i]) + (c[i] + d[i])) * inv);
  return acc;
}

// GCC 12 warns falsely about the undefined pass-through operand inside its AVX-512
// intrinsics (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
__attribute__((target("avx512f"))) double intersectionVote4Avx512(const float* objv, const float* const* q, size_t m,
                                                                  double total) {
  if (total <= 0) return 0.0;
  const float inv = static_cast<float>(1.0 / total);
  const float *a = q[0], *b = q[1], *c = q[2], *d = q[3];
  const __m512 vinv = _mm512_set1_ps(inv);
  __m512d s0 = _mm512_setzero_pd(), s1 = _mm512_setzero_pd();
  size_t i = 0;
  for (; i + 16 <= m; i += 16) {
    const __m512 w = _mm512_add_ps(_mm512_add_ps(_mm512_loadu_ps(a + i), _mm512_loadu_ps(b + i)),
                                   _mm512_add_ps(_mm512_loadu_ps(c + i), _mm512_loadu_ps(d + i)));
    const __m512 t = _mm512_min_ps(_mm512_loadu_ps(objv + i), _mm512_mul_ps(w, vinv));
    s0 = _mm512_add_pd(s0, _mm512_cvtps_pd(_mm512_castps512_ps256(t)));
    s1 = _mm512_add_pd(s1, _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(t), 1))));
  }
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, _mm512_add_pd(s0, s1));
  double acc = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
  for (; i < m; ++i) acc += std::min(objv[i], ((a[i] + b[i]) + (c[i] + d[i])) * inv);
  return acc;
}
#pragma GCC diagnostic pop
#endif

double intersectionVote4(const float* objv, const float* const* q, size_t m, double total, int level) {
#if defined(__x86_64__) && defined(__GNUC__)
  if (level >= 2) return intersectionVote4Avx512(objv, q, m, total);
  if (level >= 1) return intersectionVote4Avx2(objv, q, m, total);
#endif
  return intersectionVote4Generic(objv, q, m, total);
}

}  // namespace

VoteMatrix computeObjectVoteMatrix(const cv::Mat& labels, const CooccurrenceLayout& layout,
                                   const std::vector<float>& obj, const DetectionParams& p) {
  if (p.window_px < 1 || p.stride_px < 1) throw Error("detection: window and stride must be >= 1 px");
  if (p.window_px % p.stride_px != 0)
    throw Error("detection: the window (" + std::to_string(p.window_px) + " px) must be a multiple of the stride (" +
                std::to_string(p.stride_px) + " px)");
  if (static_cast<int>(obj.size()) != layout.bins()) throw Error("detection: object histogram has the wrong number of bins");
  if (labels.type() != CV_16S || labels.empty()) throw Error("detection: labels must be a non-empty CV_16S image");
  std::vector<int> nz;
  std::vector<float> objv;
  for (int b = 0; b < layout.bins(); ++b)
    if (obj[b] > 0) { nz.push_back(b); objv.push_back(obj[b]); }
  const int cell = p.stride_px, k = p.window_px / p.stride_px;
  const int R = (labels.rows + cell - 1) / cell, C = (labels.cols + cell - 1) / cell;
  // The ring holds k rows of C cells of m + 1 counts.
  const double ring_floats = static_cast<double>(k) * C * (nz.size() + 1);
  if (ring_floats > 1.0e8)
    throw Error("detection: " + std::to_string(k) + " x " + std::to_string(C) + " cells of " + std::to_string(nz.size() + 1) +
                " bins exceed 400 MB; use a larger stride or fewer clusters");
  CompactPairCounter counter(labels, layout, nz);
  const size_t m = nz.size(), k1 = static_cast<size_t>(counter.compactBins());  // m + 1
  const int rows = std::max(1, R - k + 1), cols = std::max(1, C - k + 1);
  VoteMatrix vm;
  vm.stride_px = p.stride_px;
  vm.window_px = p.window_px;
  vm.votes = cv::Mat(rows, cols, CV_32F, cv::Scalar(0));
  // A ring of k cell rows; window row wr needs cell rows wr .. min(wr + k, R) - 1.
  std::vector<float> ring(static_cast<size_t>(k) * C * k1), vsum(static_cast<size_t>(C) * k1), win(k1);
  std::vector<double> ring_total(static_cast<size_t>(k) * C), vtotal(C);
  const int level = detail::searchSimdLevel();
  // Windows of 2 x 2 whole cells (the 50 % overlap default) sum their four cells inside the
  // vote; other shapes sum the window's cells first.
  const bool four_cells = k == 2 && R >= 2 && C >= 2 && p.similarity == Similarity::kIntersection;
  int next_row = 0;
  for (int wr = 0; wr < rows; ++wr) {
    const int last = std::min(wr + k, R);
    for (; next_row < last; ++next_row) {
      const int slot = next_row % k;
      for (int c = 0; c < C; ++c) {
        float* out = ring.data() + (static_cast<size_t>(slot) * C + c) * k1;
        // The total over the object bins and the other pairs: all pairs anchored in the cell.
        ring_total[static_cast<size_t>(slot) * C + c] = counter.count(cv::Rect(c * cell, next_row * cell, cell, cell), out);
      }
    }
    if (four_cells) {
      const float* r0 = ring.data() + static_cast<size_t>(wr % 2) * C * k1;
      const float* r1 = ring.data() + static_cast<size_t>((wr + 1) % 2) * C * k1;
      const double* t0 = ring_total.data() + static_cast<size_t>(wr % 2) * C;
      const double* t1 = ring_total.data() + static_cast<size_t>((wr + 1) % 2) * C;
      for (int wc = 0; wc < cols; ++wc) {
        const float* q[4] = {r0 + wc * k1, r0 + (wc + 1) * k1, r1 + wc * k1, r1 + (wc + 1) * k1};
        const double total = (t0[wc] + t0[wc + 1]) + (t1[wc] + t1[wc + 1]);
        vm.votes.at<float>(wr, wc) = static_cast<float>(intersectionVote4(objv.data(), q, m, total, level));
      }
      continue;
    }
    // Vertical sums of the window's cell rows, then horizontal sums per window.
    std::fill(vsum.begin(), vsum.end(), 0.0f);
    std::fill(vtotal.begin(), vtotal.end(), 0.0);
    for (int r = wr; r < last; ++r) {
      const int slot = r % k;
      for (int c = 0; c < C; ++c) {
        const float* h = ring.data() + (static_cast<size_t>(slot) * C + c) * k1;
        float* v = vsum.data() + static_cast<size_t>(c) * k1;
        for (size_t i = 0; i < k1; ++i) v[i] += h[i];
        vtotal[c] += ring_total[static_cast<size_t>(slot) * C + c];
      }
    }
    for (int wc = 0; wc < cols; ++wc) {
      std::fill(win.begin(), win.end(), 0.0f);
      double total = 0;
      for (int dc = 0; dc < k && wc + dc < C; ++dc) {
        const float* v = vsum.data() + static_cast<size_t>(wc + dc) * k1;
        for (size_t i = 0; i < m; ++i) win[i] += v[i];
        total += vtotal[wc + dc];
      }
      const double vote = p.similarity == Similarity::kIntersection ? intersectionVote(objv.data(), win.data(), m, total)
                                                                    : chiSquareVote(objv.data(), win.data(), m, total);
      vm.votes.at<float>(wr, wc) = static_cast<float>(vote);
    }
  }
  return vm;
}

std::vector<cv::Point> localMaxima(const cv::Mat& votes, int max_count) {
  std::vector<std::pair<float, cv::Point>> found;
  for (int r = 0; r < votes.rows; ++r)
    for (int c = 0; c < votes.cols; ++c) {
      const float v = votes.at<float>(r, c);
      bool is_max = true;
      for (int dr = -1; dr <= 1 && is_max; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          if (!dr && !dc) continue;
          const int rr = r + dr, cc = c + dc;
          if (rr < 0 || cc < 0 || rr >= votes.rows || cc >= votes.cols) continue;
          const float w = votes.at<float>(rr, cc);
          // Plateaus: the first cell in scan order wins.
          if (w > v || (w == v && (rr < r || (rr == r && cc < c)))) { is_max = false; break; }
        }
      if (is_max) found.push_back({v, {c, r}});
    }
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<cv::Point> out;
  for (size_t i = 0; i < found.size() && static_cast<int>(i) < max_count; ++i) out.push_back(found[i].second);
  return out;
}

cv::Rect growSegment(const VoteMatrix& vm, cv::Point peak, double phi, cv::Size image_size) {
  const cv::Mat& v = vm.votes;
  const double top = v.at<float>(peak);
  int r0 = peak.y, r1 = peak.y, c0 = peak.x, c1 = peak.x;  // inclusive cell range
  if (top > 0) {
    for (;;) {
      // Candidate expansions: the mean of the new border cells over the peak vote.
      double best = -1;
      int which = -1;
      auto consider = [&](int side, double mean) { if (mean / top >= phi && mean > best) { best = mean; which = side; } };
      auto rowMean = [&](int r) { double s = 0; for (int c = c0; c <= c1; ++c) s += v.at<float>(r, c); return s / (c1 - c0 + 1); };
      auto colMean = [&](int c) { double s = 0; for (int r = r0; r <= r1; ++r) s += v.at<float>(r, c); return s / (r1 - r0 + 1); };
      if (r0 > 0) consider(0, rowMean(r0 - 1));
      if (r1 + 1 < v.rows) consider(1, rowMean(r1 + 1));
      if (c0 > 0) consider(2, colMean(c0 - 1));
      if (c1 + 1 < v.cols) consider(3, colMean(c1 + 1));
      if (which < 0) break;
      if (which == 0) --r0; else if (which == 1) ++r1; else if (which == 2) --c0; else ++c1;
    }
  }
  cv::Rect a = vm.window(r0, c0), b = vm.window(r1, c1);
  return (a | b) & cv::Rect(cv::Point(), image_size);
}

std::vector<Hypothesis> rankedHypotheses(const VoteMatrix& vm, const DetectionParams& p, cv::Size image_size) {
  std::vector<Hypothesis> out;
  for (const auto& pk : localMaxima(vm.votes, std::max(1, p.max_hypotheses))) {
    Hypothesis h;
    h.window = vm.window(pk.y, pk.x) & cv::Rect(cv::Point(), image_size);
    h.score = vm.votes.at<float>(pk);
    h.segment = growSegment(vm, pk, p.phi, image_size);
    out.push_back(h);
  }
  return out;
}

void prepareSearch() { cv::ocl::setUseOpenCL(false); }

Detection detectObject(const cv::Mat& image, const LearnedObject& object, const DetectionParams& p) {
  Detection d;
  d.labels = object.quantize(image);
  d.vote_matrix = computeObjectVoteMatrix(d.labels, object.layout(), object.histogram, p);
  d.hypotheses = rankedHypotheses(d.vote_matrix, p, image.size());
  return d;
}

std::vector<Detection> detectObjectsShared(const cv::Mat& image, const std::vector<LearnedObject>& objects,
                                           const DetectionParams& p) {
  if (objects.empty()) return {};
  const auto& s0 = objects[0].scheme;
  for (const auto& o : objects) {
    if (o.d_max_px != objects[0].d_max_px || o.scheme.clusters() != s0.clusters() || o.scheme.dims() != s0.dims() ||
        cv::norm(o.scheme.centers(), s0.centers(), cv::NORM_INF) != 0 || !(o.spec.channels == objects[0].spec.channels))
      throw Error("shared detection: '" + o.name + "' has another cluster scheme than '" + objects[0].name + "'");
  }
  cv::Mat labels = objects[0].quantize(image);
  CellHistograms cells = computeCellHistograms(labels, objects[0].layout(), p.stride_px);
  std::vector<Detection> out;
  for (const auto& o : objects) {
    Detection d;
    d.labels = labels;
    d.vote_matrix = computeVoteMatrix(cells, o.histogram, p, image.size());
    d.hypotheses = rankedHypotheses(d.vote_matrix, p, image.size());
    out.push_back(std::move(d));
  }
  return out;
}

HistogramIntegralImage::HistogramIntegralImage(const CellHistograms& c)
    : rows_(c.rows), cols_(c.cols), bins_(c.bins), cell_px_(c.cell_px) {
  data_.assign(static_cast<size_t>(rows_ + 1) * (cols_ + 1) * bins_, 0.0f);
  // Dynamic programming: I(r+1, c+1) = cell(r, c) + I(r, c+1) + I(r+1, c) - I(r, c).
  for (int r = 0; r < rows_; ++r)
    for (int q = 0; q < cols_; ++q) {
      float* o = data_.data() + (static_cast<size_t>(r + 1) * (cols_ + 1) + q + 1) * bins_;
      const float* up = at(r, q + 1);
      const float* left = at(r + 1, q);
      const float* diag = at(r, q);
      const float* cell = c.cell(r, q);
      for (int b = 0; b < bins_; ++b) o[b] = cell[b] + up[b] + left[b] - diag[b];
    }
}

void HistogramIntegralImage::block(int r0, int c0, int r1, int c1, float* out) const {
  const float* A = at(r0, c0);
  const float* B = at(r0, c1);
  const float* C = at(r1, c0);
  const float* D = at(r1, c1);
  for (int b = 0; b < bins_; ++b) out[b] = std::max(0.0f, A[b] + D[b] - B[b] - C[b]);  // Fig. 3.4
}

Hypothesis integralImageSearch(const cv::Mat& labels, const LearnedObject& object, const IntegralSearchParams& p) {
  if (p.cell_px < 1 || p.min_side_px < 1) throw Error("integral search: cell_px and min_side_px must be >= 1");
  const auto layout = object.layout();
  CellHistograms cells = computeCellHistograms(labels, layout, p.cell_px);
  HistogramIntegralImage ii(cells);
  const double aspect = static_cast<double>(object.box.width) / std::max(1, object.box.height);
  const int split = p.nine_subwindows ? 3 : 1;
  const int max_side = p.max_side_px > 0 ? p.max_side_px : labels.rows;
  std::vector<float> h(ii.bins());
  Hypothesis best;
  best.score = -1;
  for (int hc = split; hc <= ii.rows(); hc += split) {
    if (hc * p.cell_px < p.min_side_px) continue;
    if (hc * p.cell_px > max_side) break;
    int wc = static_cast<int>(std::lround(hc * aspect / split)) * split;
    wc = std::max(wc, split);
    if (wc > ii.cols()) continue;
    for (int r = 0; r + hc <= ii.rows(); ++r)
      for (int c = 0; c + wc <= ii.cols(); ++c) {
        double score = 0;
        for (int sr = 0; sr < split; ++sr)
          for (int sc = 0; sc < split; ++sc) {
            const int r0 = r + hc * sr / split, r1 = r + hc * (sr + 1) / split;
            const int c0 = c + wc * sc / split, c1 = c + wc * (sc + 1) / split;
            ii.block(r0, c0, r1, c1, h.data());
            double total = 0;
            for (float v : h) total += v;
            const auto& ref = split == 3 ? object.sub_histograms[sr * 3 + sc] : object.histogram;
            score += vote(ref, h.data(), total, Similarity::kIntersection);
          }
        score /= split * split;
        if (score > best.score + 1e-6) {  // ties: the smallest, first rectangle
          best.score = score;
          best.window = cv::Rect(c * p.cell_px, r * p.cell_px, wc * p.cell_px, hc * p.cell_px) &
                        cv::Rect(0, 0, labels.cols, labels.rows);
          best.segment = best.window;
        }
      }
  }
  if (best.score < 0) throw Error("integral search: image too small for the smallest rectangle");
  return best;
}

}  // namespace apprentice::vision
