// Colour and receptive field cooccurrence histograms (thesis 3.3, 3.4): counts of pairs of
// quantized pixels closer than d_max, with the two similarity measures of eqs. 3.1 and 3.2.
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace apprentice::vision {

/// Where the pair counts go. Pairs are unordered, so the N x N histogram is symmetric and is
/// stored folded: one bin per label pair a <= b, N (N + 1) / 2 bins. The pair offsets are the
/// half disk dx^2 + dy^2 <= d_max^2 with (dy > 0) or (dy == 0 and dx >= 0): every unordered
/// pair once, and the distance-0 pair (p, p) once (with d_max = 0 a plain histogram).
class CooccurrenceLayout {
 public:
  /// Throws Error unless 1 <= clusters <= 1000 and 0 <= d_max_px <= 64.
  CooccurrenceLayout(int clusters, int d_max_px);
  int clusters() const { return n_; }
  int dMaxPx() const { return d_max_; }
  /// Number of folded bins, N (N + 1) / 2.
  int bins() const { return bins_; }
  /// Folded bin of the pair (a, b), labels in [0, N).
  int bin(int a, int b) const { return fold_[a * (n_ + 1) + b]; }
  /// Pair offsets (dx, dy) of the half disk.
  const std::vector<cv::Point>& offsets() const { return offsets_; }
  /// (N + 1) x (N + 1) table; label N stands for background and maps to bin bins() (a dump).
  const std::vector<int32_t>& foldTable() const { return fold_; }

 private:
  int n_, d_max_, bins_;
  std::vector<cv::Point> offsets_;
  std::vector<int32_t> fold_;
};

/// Raw pair counts of a CV_16S label image (kBackgroundLabel = -1 is skipped) for the pairs
/// whose first pixel (the anchor) lies in `anchors` (default: whole image) and whose second
/// pixel lies anywhere in the image. bins() values.
std::vector<float> cooccurrenceCounts(const cv::Mat& labels, const CooccurrenceLayout& layout,
                                      cv::Rect anchors = cv::Rect());

/// h / sum(h) (the normalization "with the total number of pixel pairs", 3.3.3). Returns the
/// sum; a zero histogram stays zero.
double normalizeHistogram(std::vector<float>& h);

/// Histogram intersection, eq. 3.1: sum_n min(h1[n], h2[n]); higher is better, 1 = equal
/// normalized histograms. Throws Error when the sizes differ.
double histogramIntersection(const std::vector<float>& h1, const std::vector<float>& h2);

/// Chi-square, eq. 3.2: sum_n (h1[n] - h2[n])^2 / (h1[n] + h2[n]) over bins where the
/// denominator is non-zero; lower is better, in [0, 2] for normalized histograms.
double chiSquare(const std::vector<float>& h1, const std::vector<float>& h2);

/// Pair counts of a grid of square cells of cell_px pixels (anchors in the cell, partners
/// anywhere): the building block of the window search (3.3.4) and of the integral image
/// (3.4.3.1), computed once per image in one pass over the pixels.
struct CellHistograms {
  int rows = 0, cols = 0;   ///< cells; the last row/column may be partial
  int cell_px = 0;
  int bins = 0;
  std::vector<float> counts;  ///< rows * cols * bins, cell-major
  std::vector<double> totals; ///< rows * cols: each cell's pair count (sum of its bins)
  const float* cell(int r, int c) const { return counts.data() + (static_cast<size_t>(r) * cols + c) * bins; }
};

/// Throws Error when cell_px < 1 or the labels are not CV_16S. With parallel, rows of cells
/// are counted on all cores (OpenCV's thread pool); the counts are the same.
CellHistograms computeCellHistograms(const cv::Mat& labels, const CooccurrenceLayout& layout,
                                     int cell_px, bool parallel = false);

/// Pair counts restricted to a few bins, for searching one object: only the bins where the
/// object's histogram is non-zero can add to eq. 3.1 (and for eq. 3.2 the others add just
/// their window frequency), so a window needs its counts on those bins plus its total. The
/// counter keeps `keep` bins (ascending folded bin indices) as compact bins 0..K-1 and sums
/// every other pair of two quantized pixels into compact bin K; pairs with a background
/// partner are dropped. One instance per image (it pads the labels once); not thread-safe.
class CompactPairCounter {
 public:
  /// Throws Error when the labels are not CV_16S, a label is >= N or `keep` is not an
  /// ascending list of bins of the layout.
  CompactPairCounter(const cv::Mat& labels, const CooccurrenceLayout& layout, const std::vector<int>& keep);
  /// K + 1 values per count.
  int compactBins() const { return k_ + 1; }
  /// Counts of the pairs anchored in rect (clipped to the image) into out[0..K]; returns
  /// their sum, the number of pairs of two quantized pixels anchored in rect.
  double count(cv::Rect rect, float* out);

 private:
  int k_, pad_, n1_ = 0;
  cv::Size size_;
  cv::Mat padded_;
  std::vector<ptrdiff_t> rel_;
  std::vector<int32_t> table_;   // (N + 1) x (N + 1) -> compact bin, K + 1 = dropped
  std::vector<uint16_t> sub_;    // 4 interleaved copies of K + 2 counters
};

}  // namespace apprentice::vision
