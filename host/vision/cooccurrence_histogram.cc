#include "host/vision/cooccurrence_histogram.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core/utility.hpp>

#include "common/error.h"
#include "host/vision/cluster_scheme.h"

namespace apprentice::vision {
namespace {

// Labels shifted into [0, N] (N = background) and padded by d_max with background, so the
// pair loop needs neither bounds checks nor branches.
cv::Mat padLabels(const cv::Mat& labels, int n, int pad) {
  if (labels.type() != CV_16S) throw Error("cooccurrence: labels must be CV_16S");
  cv::Mat out(labels.rows + 2 * pad, labels.cols + 2 * pad, CV_16S, cv::Scalar(n));
  for (int y = 0; y < labels.rows; ++y) {
    const int16_t* s = labels.ptr<int16_t>(y);
    int16_t* d = out.ptr<int16_t>(y + pad) + pad;
    for (int x = 0; x < labels.cols; ++x) {
      if (s[x] >= n) throw Error("cooccurrence: label " + std::to_string(s[x]) + " >= N = " + std::to_string(n));
      d[x] = s[x] < 0 ? static_cast<int16_t>(n) : s[x];
    }
  }
  return out;
}

// One anchor's pairs: the partner at offset rel[k] from the anchor p, folded through the
// anchor's row f of the bin table, counted in sub-histogram k % 4.
template <typename T>
inline void addAnchorPairs(const int32_t* f, const int16_t* p, const ptrdiff_t* rel, size_t no, T* s0, T* s1,
                           T* s2, T* s3) {
  size_t k = 0;
  for (; k + 4 <= no; k += 4) {
    ++s0[f[p[rel[k]]]];
    ++s1[f[p[rel[k + 1]]]];
    ++s2[f[p[rel[k + 2]]]];
    ++s3[f[p[rel[k + 3]]]];
  }
  for (; k < no; ++k) ++s0[f[p[rel[k]]]];
}

// Adds the pairs anchored in rect (image coordinates) to acc (bins + 1 entries, last = dump).
// Four interleaved sub-histograms (offset k goes to copy k % 4) break the store-to-load chains
// of repeated increments of one bin (neighbours mostly share labels, background partners all
// hit the dump bin); T is uint16_t when the counts cannot overflow it.
template <typename T>
void accumulateT(const cv::Mat& padded, int pad, const CooccurrenceLayout& layout, cv::Rect rect,
                 const std::vector<ptrdiff_t>& rel, int32_t* acc) {
  const int n1 = layout.clusters() + 1;
  const int32_t* fold = layout.foldTable().data();
  const int bg = layout.clusters();
  const size_t no = rel.size();
  const size_t stride = static_cast<size_t>(layout.bins()) + 1;
  std::vector<T> sub(4 * stride, 0);
  T* s0 = sub.data();
  T* s1 = s0 + stride;
  T* s2 = s1 + stride;
  T* s3 = s2 + stride;
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    const int16_t* row = padded.ptr<int16_t>(y + pad) + pad;
    for (int x = rect.x; x < rect.x + rect.width; ++x) {
      const int a = row[x];
      if (a == bg) continue;
      addAnchorPairs(fold + a * n1, row + x, rel.data(), no, s0, s1, s2, s3);
    }
  }
  for (size_t b = 0; b < stride; ++b) acc[b] += int32_t(s0[b]) + s1[b] + s2[b] + s3[b];
}

void accumulate(const cv::Mat& padded, int pad, const CooccurrenceLayout& layout, cv::Rect rect,
                const std::vector<ptrdiff_t>& rel, int32_t* acc) {
  const long long worst = static_cast<long long>(rect.area()) * ((rel.size() + 3) / 4 + 1);
  if (worst < 65535) accumulateT<uint16_t>(padded, pad, layout, rect, rel, acc);
  else accumulateT<int32_t>(padded, pad, layout, rect, rel, acc);
}

std::vector<ptrdiff_t> relativeOffsets(const cv::Mat& padded, const CooccurrenceLayout& layout) {
  std::vector<ptrdiff_t> rel;
  const ptrdiff_t stride = static_cast<ptrdiff_t>(padded.step1());
  for (const auto& o : layout.offsets()) rel.push_back(o.y * stride + o.x);
  return rel;
}

}  // namespace

CooccurrenceLayout::CooccurrenceLayout(int clusters, int d_max_px) : n_(clusters), d_max_(d_max_px) {
  if (clusters < 1 || clusters > 1000) throw Error("cooccurrence: N = " + std::to_string(clusters) + " must be in [1, 1000]");
  if (d_max_px < 0 || d_max_px > 64) throw Error("cooccurrence: d_max = " + std::to_string(d_max_px) + " must be in [0, 64]");
  bins_ = n_ * (n_ + 1) / 2;
  fold_.assign((n_ + 1) * (n_ + 1), bins_);
  for (int a = 0; a < n_; ++a)
    for (int b = 0; b < n_; ++b) {
      const int lo = std::min(a, b), hi = std::max(a, b);
      // Row-major upper triangle: rows before lo hold N + (N-1) + ... bins.
      fold_[a * (n_ + 1) + b] = lo * n_ - lo * (lo - 1) / 2 + (hi - lo);
    }
  const int r2 = d_max_ * d_max_;
  for (int dy = 0; dy <= d_max_; ++dy)
    for (int dx = -d_max_; dx <= d_max_; ++dx) {
      if (dx * dx + dy * dy > r2) continue;
      if (dy == 0 && dx < 0) continue;
      offsets_.emplace_back(dx, dy);
    }
}

std::vector<float> cooccurrenceCounts(const cv::Mat& labels, const CooccurrenceLayout& layout,
                                      cv::Rect anchors) {
  const int pad = layout.dMaxPx();
  cv::Mat padded = padLabels(labels, layout.clusters(), pad);
  const cv::Rect full(0, 0, labels.cols, labels.rows);
  anchors = anchors.area() == 0 ? full : (anchors & full);
  std::vector<int32_t> acc(layout.bins() + 1, 0);
  accumulate(padded, pad, layout, anchors, relativeOffsets(padded, layout), acc.data());
  return std::vector<float>(acc.begin(), acc.end() - 1);
}

double normalizeHistogram(std::vector<float>& h) {
  double s = 0;
  for (float v : h) s += v;
  if (s > 0) {
    const float inv = static_cast<float>(1.0 / s);
    for (float& v : h) v *= inv;
  }
  return s;
}

double histogramIntersection(const std::vector<float>& h1, const std::vector<float>& h2) {
  if (h1.size() != h2.size()) throw Error("histogram intersection: sizes differ");
  double s = 0;
  for (size_t i = 0; i < h1.size(); ++i) s += std::min(h1[i], h2[i]);  // eq. 3.1
  return s;
}

double chiSquare(const std::vector<float>& h1, const std::vector<float>& h2) {
  if (h1.size() != h2.size()) throw Error("chi-square: sizes differ");
  double s = 0;
  for (size_t i = 0; i < h1.size(); ++i) {
    const double den = static_cast<double>(h1[i]) + h2[i];
    if (den > 0) s += (h1[i] - h2[i]) * static_cast<double>(h1[i] - h2[i]) / den;  // eq. 3.2
  }
  return s;
}

CellHistograms computeCellHistograms(const cv::Mat& labels, const CooccurrenceLayout& layout,
                                     int cell_px, bool parallel) {
  if (cell_px < 1) throw Error("cell histograms: cell size must be >= 1 px");
  const int pad = layout.dMaxPx();
  cv::Mat padded = padLabels(labels, layout.clusters(), pad);
  const auto rel = relativeOffsets(padded, layout);
  CellHistograms c;
  c.cell_px = cell_px;
  c.rows = (labels.rows + cell_px - 1) / cell_px;
  c.cols = (labels.cols + cell_px - 1) / cell_px;
  c.bins = layout.bins();
  const double floats = static_cast<double>(c.rows) * c.cols * c.bins;
  if (floats > 1.0e8)
    throw Error("cell histograms: " + std::to_string(c.rows * c.cols) + " cells of " + std::to_string(c.bins) +
                " bins exceed 400 MB; use larger cells (window) or fewer clusters");
  c.counts.assign(static_cast<size_t>(c.rows) * c.cols * c.bins, 0.0f);
  c.totals.assign(static_cast<size_t>(c.rows) * c.cols, 0.0);
  auto count_rows = [&](const cv::Range& rows) {
    std::vector<int32_t> acc(c.bins + 1);
    for (int r = rows.start; r < rows.end; ++r)
      for (int q = 0; q < c.cols; ++q) {
        std::fill(acc.begin(), acc.end(), 0);
        cv::Rect rect(q * cell_px, r * cell_px, cell_px, cell_px);
        rect &= cv::Rect(0, 0, labels.cols, labels.rows);
        accumulate(padded, pad, layout, rect, rel, acc.data());
        float* out = c.counts.data() + (static_cast<size_t>(r) * c.cols + q) * c.bins;
        long long total = 0;
        for (int b = 0; b < c.bins; ++b) {
          out[b] = static_cast<float>(acc[b]);
          total += acc[b];
        }
        c.totals[static_cast<size_t>(r) * c.cols + q] = static_cast<double>(total);
      }
  };
  if (parallel)
    cv::parallel_for_(cv::Range(0, c.rows), count_rows);
  else
    count_rows(cv::Range(0, c.rows));
  return c;
}

CompactPairCounter::CompactPairCounter(const cv::Mat& labels, const CooccurrenceLayout& layout,
                                       const std::vector<int>& keep)
    : k_(static_cast<int>(keep.size())), pad_(layout.dMaxPx()), size_(labels.size()) {
  for (size_t i = 0; i < keep.size(); ++i)
    if (keep[i] < 0 || keep[i] >= layout.bins() || (i > 0 && keep[i] <= keep[i - 1]))
      throw Error("compact pair counter: kept bins must be ascending bins of the layout");
  padded_ = padLabels(labels, layout.clusters(), pad_);
  rel_ = relativeOffsets(padded_, layout);
  // Folded bin -> compact bin: kept bins 0..K-1, other pairs K, background partner K + 1.
  std::vector<int32_t> compact(static_cast<size_t>(layout.bins()) + 1, k_);
  compact[layout.bins()] = k_ + 1;
  for (int i = 0; i < k_; ++i) compact[keep[i]] = i;
  n1_ = layout.clusters() + 1;
  table_.resize(layout.foldTable().size());
  for (size_t i = 0; i < table_.size(); ++i) table_[i] = compact[layout.foldTable()[i]];
  sub_.assign(4 * (static_cast<size_t>(k_) + 2), 0);
}

double CompactPairCounter::count(cv::Rect rect, float* out) {
  rect &= cv::Rect(cv::Point(), size_);
  const int n1 = n1_, bg = n1_ - 1;
  const size_t stride = static_cast<size_t>(k_) + 2, no = rel_.size();
  // uint16 counters: each of the four copies gets at most ceil(offsets / 4) pairs per anchor,
  // so they are flushed into int32 ones every `flush` anchors when a cell could overflow them.
  const int flush = static_cast<int>(65535 / ((no + 3) / 4 + 1));
  std::vector<int32_t> wide;
  if (static_cast<long long>(rect.area()) > flush) wide.assign(stride, 0);
  int since_flush = 0;
  uint16_t* s0 = sub_.data();
  uint16_t* s1 = s0 + stride;
  uint16_t* s2 = s1 + stride;
  uint16_t* s3 = s2 + stride;
  const int32_t* table = table_.data();
  int anchors = 0;
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    const int16_t* row = padded_.ptr<int16_t>(y + pad_) + pad_;
    for (int x = rect.x; x < rect.x + rect.width; ++x) {
      const int a = row[x];
      if (a == bg) continue;
      ++anchors;
      addAnchorPairs(table + a * n1, row + x, rel_.data(), no, s0, s1, s2, s3);
      if (!wide.empty() && ++since_flush == flush) {
        since_flush = 0;
        for (size_t b = 0; b < stride; ++b) {
          wide[b] += int32_t(s0[b]) + s1[b] + s2[b] + s3[b];
          s0[b] = s1[b] = s2[b] = s3[b] = 0;
        }
      }
    }
  }
  long long total = 0;
  for (int b = 0; b <= k_; ++b) {
    const int32_t v = int32_t(s0[b]) + s1[b] + s2[b] + s3[b] + (wide.empty() ? 0 : wide[b]);
    out[b] = static_cast<float>(v);
    total += v;
  }
  if (anchors > 0) std::fill(sub_.begin(), sub_.end(), uint16_t(0));
  return static_cast<double>(total);
}

}  // namespace apprentice::vision
