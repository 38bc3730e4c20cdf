#include "host/vision/cooccurrence_histogram.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "host/vision/cluster_scheme.h"

namespace apprentice::vision {
namespace {

cv::Mat labels2x2() { return (cv::Mat_<int16_t>(2, 2) << 0, 1, 1, 1); }

TEST(vision_Cooccurrence, HandCountedPairsOfATinyImage) {
  CooccurrenceLayout lay(2, 1);
  ASSERT_EQ(lay.bins(), 3);
  ASSERT_EQ(lay.offsets().size(), 3u);  // (0,0), (1,0), (0,1)
  auto h = cooccurrenceCounts(labels2x2(), lay);
  // Self pairs: (0,0) x1, (1,1) x3. Horizontal: 0-1, 1-1. Vertical: 0-1, 1-1.
  EXPECT_FLOAT_EQ(h[lay.bin(0, 0)], 1);
  EXPECT_FLOAT_EQ(h[lay.bin(0, 1)], 2);
  EXPECT_FLOAT_EQ(h[lay.bin(1, 0)], 2);
  EXPECT_FLOAT_EQ(h[lay.bin(1, 1)], 5);
}

TEST(vision_Cooccurrence, BackgroundIsSkippedAndDMaxZeroIsAPlainHistogram) {
  cv::Mat l = (cv::Mat_<int16_t>(2, 3) << 0, kBackgroundLabel, 1, 1, 1, kBackgroundLabel);
  auto plain = cooccurrenceCounts(l, CooccurrenceLayout(2, 0));
  CooccurrenceLayout lay0(2, 0);
  EXPECT_FLOAT_EQ(plain[lay0.bin(0, 0)], 1);
  EXPECT_FLOAT_EQ(plain[lay0.bin(1, 1)], 3);
  EXPECT_FLOAT_EQ(plain[lay0.bin(0, 1)], 0);
  CooccurrenceLayout lay1(2, 1);
  auto h = cooccurrenceCounts(l, lay1);
  // Pairs: self 0,1,1,1; horizontal (1,0)-(1,1): 1-1; vertical (0,0)-(0,1): 0-1.
  EXPECT_FLOAT_EQ(h[lay1.bin(0, 0)], 1);
  EXPECT_FLOAT_EQ(h[lay1.bin(0, 1)], 1);
  EXPECT_FLOAT_EQ(h[lay1.bin(1, 1)], 4);
}

TEST(vision_Cooccurrence, HalfDiskOffsetsOfDMax10) {
  // 317 lattice points lie within radius 10; half of the 316 non-zero ones plus (0,0).
  EXPECT_EQ(CooccurrenceLayout(4, 10).offsets().size(), 159u);
  EXPECT_THROW(CooccurrenceLayout(0, 10), Error);
  EXPECT_THROW(CooccurrenceLayout(4, -1), Error);
}

cv::Mat pattern() {
  cv::Mat l(40, 40, CV_16S, cv::Scalar(kBackgroundLabel));
  cv::Mat p(12, 16, CV_16S);
  for (int y = 0; y < p.rows; ++y)
    for (int x = 0; x < p.cols; ++x) p.at<int16_t>(y, x) = static_cast<int16_t>((x / 3 + y / 4 * 2 + x * y) % 5);
  p.copyTo(l(cv::Rect(4, 6, 16, 12)));
  return l;
}

TEST(vision_Cooccurrence, InvariantToTranslationAndQuarterTurns) {
  CooccurrenceLayout lay(5, 4);
  auto h = cooccurrenceCounts(pattern(), lay);
  cv::Mat shifted(40, 40, CV_16S, cv::Scalar(kBackgroundLabel));
  pattern()(cv::Rect(0, 0, 28, 28)).copyTo(shifted(cv::Rect(11, 9, 28, 28)));
  EXPECT_EQ(cooccurrenceCounts(shifted, lay), h);
  cv::Mat rot;
  cv::rotate(pattern(), rot, cv::ROTATE_90_CLOCKWISE);
  EXPECT_EQ(cooccurrenceCounts(rot, lay), h);  // the disk is symmetric, so are the counts
}

TEST(vision_Cooccurrence, CellHistogramsSumToTheWholeImage) {
  CooccurrenceLayout lay(5, 3);
  auto whole = cooccurrenceCounts(pattern(), lay);
  auto cells = computeCellHistograms(pattern(), lay, 7);  // 40/7: partial last cells
  ASSERT_EQ(cells.rows, 6);
  std::vector<float> sum(lay.bins(), 0.0f);
  for (int r = 0; r < cells.rows; ++r)
    for (int c = 0; c < cells.cols; ++c)
      for (int b = 0; b < lay.bins(); ++b) sum[b] += cells.cell(r, c)[b];
  EXPECT_EQ(sum, whole);
}

TEST(vision_Similarity, IntersectionAndChiSquareOnKnownHistograms) {
  std::vector<float> a = {0.5f, 0.5f, 0.0f}, b = {0.5f, 0.0f, 0.5f};
  EXPECT_DOUBLE_EQ(histogramIntersection(a, a), 1.0);
  EXPECT_DOUBLE_EQ(histogramIntersection(a, b), 0.5);   // eq. 3.1
  EXPECT_DOUBLE_EQ(chiSquare(a, a), 0.0);
  EXPECT_DOUBLE_EQ(chiSquare(a, b), 1.0);               // eq. 3.2: 0.25/0.5 + 0.25/0.5
  std::vector<float> c = {0.0f, 0.0f, 1.0f}, d = {1.0f, 0.0f, 0.0f};
  EXPECT_DOUBLE_EQ(histogramIntersection(c, d), 0.0);
  EXPECT_DOUBLE_EQ(chiSquare(c, d), 2.0);
  std::vector<float> raw = {2, 6, 0, 0};
  EXPECT_DOUBLE_EQ(normalizeHistogram(raw), 8.0);
  EXPECT_FLOAT_EQ(raw[1], 0.75f);
  EXPECT_THROW(histogramIntersection(a, raw), Error);
}

}  // namespace
}  // namespace apprentice::vision
