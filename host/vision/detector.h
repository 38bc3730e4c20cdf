// Object detection with cooccurrence histograms (thesis 3.3.4): the vote matrix of search
// windows, ranked hypotheses, segmentation by window growing (3.3.4.1) and the integral-image
// search over many square sizes with the nine-subwindow representation (3.4.3).
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "host/vision/cooccurrence_histogram.h"
#include "host/vision/object_model.h"

namespace apprentice::vision {

enum class Similarity {
  kIntersection,  ///< eq. 3.1 (the thesis's choice for detection)
  kChiSquare,     ///< eq. 3.2, turned into a vote 1 - chi^2 / 2 so higher is better
};

struct DetectionParams {
  int window_px = 40;          ///< search window side (3.5.5: 40)
  int stride_px = 20;          ///< window shift; 20 = 50 % overlap
  double phi = 0.45;           ///< segmentation threshold Phi, in [0.3, 0.6] (3.3.4.1)
  int max_hypotheses = 5;
  Similarity similarity = Similarity::kIntersection;
};

/// Votes mu(h_object, h_window) of windows placed every stride_px (3.3.4). votes(r, c) is the
/// window with top-left (c * stride_px, r * stride_px).
struct VoteMatrix {
  cv::Mat votes;  ///< CV_32F
  int stride_px = 20;
  int window_px = 40;
  /// Pixel rectangle of window (r, c).
  cv::Rect window(int r, int c) const { return {c * stride_px, r * stride_px, window_px, window_px}; }
};

/// One object location hypothesis, pixels.
struct Hypothesis {
  cv::Rect window;     ///< the search window of the vote
  cv::Rect segment;    ///< grown segmentation (3.3.4.1); equals window when not grown
  double score = 0;    ///< the vote
  cv::Point2d center() const { return {segment.x + segment.width / 2.0, segment.y + segment.height / 2.0}; }
};

/// Vote matrix from precomputed cell histograms (cell_px must divide window_px and equal
/// stride_px). Throws Error on inconsistent sizes.
VoteMatrix computeVoteMatrix(const CellHistograms& cells, const std::vector<float>& object_histogram,
                             const DetectionParams& params, cv::Size image_size);

/// The same vote matrix straight from a label image, for one object: pairs are counted only
/// into the object's non-zero bins plus one bin for the rest (CompactPairCounter), and cell
/// rows are streamed through a buffer of window-height rows, so a search touches K + 1
/// counters per cell instead of N (N + 1) / 2. Equal to computeVoteMatrix on
/// computeCellHistograms up to rounding of the sums (1e-6). Throws Error like it.
VoteMatrix computeObjectVoteMatrix(const cv::Mat& labels, const CooccurrenceLayout& layout,
                                   const std::vector<float>& object_histogram, const DetectionParams& params);

/// Local maxima of the vote matrix (8-neighbourhood), strongest first, at most max_count.
std::vector<cv::Point> localMaxima(const cv::Mat& votes, int max_count);

/// Grows the window at `peak` by adjacent rows or columns of vote cells while the mean vote of
/// the new border cells over the peak vote stays >= phi (3.3.4.1). Returns pixels.
cv::Rect growSegment(const VoteMatrix& vm, cv::Point peak, double phi, cv::Size image_size);

/// Ranked hypotheses (strongest first) with their segmentations.
std::vector<Hypothesis> rankedHypotheses(const VoteMatrix& vm, const DetectionParams& params,
                                         cv::Size image_size);

/// Does the one-time work a process's first search would otherwise pay inside it (OpenCV's
/// lazy initialization; the search uses no OpenCL: cv::Mat only), so that a command times the
/// search itself and reports this apart. Idempotent.
void prepareSearch();

/// Full search of one object in one image: quantize with the object's scheme, cell
/// histograms, vote matrix, hypotheses. Throws Error for unusable images.
struct Detection {
  VoteMatrix vote_matrix;
  std::vector<Hypothesis> hypotheses;  ///< strongest first; never empty for a valid image
  cv::Mat labels;                      ///< the quantized image (CV_16S)
};
Detection detectObject(const cv::Mat& image, const LearnedObject& object,
                       const DetectionParams& params = {});

/// Searches several objects that share one cluster scheme (trainObjectsShared): the image is
/// quantized and its cell histograms built once, then one vote matrix per object. Throws
/// Error when the objects' schemes or d_max differ.
std::vector<Detection> detectObjectsShared(const cv::Mat& image, const std::vector<LearnedObject>& objects,
                                           const DetectionParams& params = {});

/// The integral image of cell histograms (3.4.3.1): I(r, c) = sum of cells above and left, so
/// the histogram of any block of cells is A + D - B - C.
class HistogramIntegralImage {
 public:
  explicit HistogramIntegralImage(const CellHistograms& cells);
  /// Raw pair counts of cells [r0, r1) x [c0, c1) into out (bins values).
  void block(int r0, int c0, int r1, int c1, float* out) const;
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int bins() const { return bins_; }
  int cellPx() const { return cell_px_; }

 private:
  const float* at(int r, int c) const { return data_.data() + (static_cast<size_t>(r) * (cols_ + 1) + c) * bins_; }
  int rows_, cols_, bins_, cell_px_;
  std::vector<float> data_;
};

struct IntegralSearchParams {
  int cell_px = 8;             ///< position and size step of the squares
  int min_side_px = 24;        ///< smallest rectangle height
  int max_side_px = 0;         ///< largest; 0 = image height
  bool nine_subwindows = true; ///< score = mean of the 9 sub-histogram intersections (3.5.4)
};

/// Searches rectangles of the training box's aspect ratio at every cell position and size;
/// returns the best (its score is the mean intersection). 3.4.3.
Hypothesis integralImageSearch(const cv::Mat& labels, const LearnedObject& object,
                               const IntegralSearchParams& params = {});

}  // namespace apprentice::vision
