#include "host/vision/detector.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "common/error.h"

namespace apprentice::vision {
namespace {

// The object: a 3x3 layout of red, green and blue blocks; the scene: 200x120 of yellow,
// magenta and cyan 5-px squares with the object pasted into it.
cv::Mat objectPatch(int side = 40, int = 5) {
  cv::Mat o(side, side, CV_8UC3);
  const cv::Vec3b colors[3] = {{20, 20, 200}, {20, 200, 20}, {200, 30, 30}};
  const int layout[3][3] = {{0, 1, 2}, {1, 1, 0}, {2, 0, 0}};
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) o.at<cv::Vec3b>(y, x) = colors[layout[std::min(2, 3 * y / side)][std::min(2, 3 * x / side)]];
  return o;
}

cv::Mat scene(cv::Rect where, int cell = 5) {
  cv::Mat s(120, 200, CV_8UC3);
  const cv::Vec3b colors[3] = {{20, 200, 200}, {200, 20, 200}, {200, 200, 20}};
  std::mt19937 rng(5);
  for (int y = 0; y < s.rows; y += 5)
    for (int x = 0; x < s.cols; x += 5) s(cv::Rect(x, y, 5, 5)).setTo(cv::Scalar(colors[rng() % 3]));
  cv::Mat o;
  cv::resize(objectPatch(40, 5), o, where.size(), 0, 0, cv::INTER_NEAREST);
  o.copyTo(s(where));
  return s;
}

LearnedObject trainPatch() {
  TrainOptions opt;
  opt.clusters = 6;
  opt.d_max_px = 4;
  opt.with_sift = false;
  return trainObject(objectPatch(), cv::Mat(), "patch", parseDescriptorSpec("cch"), opt);
}

TEST(vision_Detector, StrongestHypothesisIsOnTheObject) {
  const cv::Rect truth(120, 60, 40, 40);
  auto obj = trainPatch();
  DetectionParams p;
  auto d = detectObject(scene(truth), obj, p);
  ASSERT_FALSE(d.hypotheses.empty());
  EXPECT_TRUE(truth.contains(cv::Point(d.hypotheses[0].center())));
  // The vote matrix: 9 x 5 windows of 40 px every 20 px; the best is exactly the object.
  EXPECT_EQ(d.vote_matrix.votes.cols, 9);
  EXPECT_EQ(d.vote_matrix.votes.rows, 5);
  EXPECT_EQ(d.hypotheses[0].window, truth);
  EXPECT_GT(d.hypotheses[0].score, 0.9);
  double mn, mx;
  cv::minMaxLoc(d.vote_matrix.votes, &mn, &mx);
  EXPECT_GE(mn, 0.0);
  EXPECT_LE(mx, 1.0 + 1e-5);
  // Windows on pure background get (almost) nothing: the scheme calls its colours background.
  EXPECT_LT(d.vote_matrix.votes.at<float>(0, 0), 0.05f);
  // The hypotheses are ranked.
  for (size_t i = 1; i < d.hypotheses.size(); ++i) EXPECT_LE(d.hypotheses[i].score, d.hypotheses[i - 1].score);
}

TEST(vision_Detector, ChiSquareVotesPeakOnTheObjectToo) {
  const cv::Rect truth(120, 60, 40, 40);
  DetectionParams p;
  p.similarity = Similarity::kChiSquare;
  auto d = detectObject(scene(truth), trainPatch(), p);
  EXPECT_TRUE(truth.contains(cv::Point(d.hypotheses[0].center())));
  EXPECT_NEAR(d.hypotheses[0].score, 1.0, 0.1);  // 1 - chi^2/2 of near-identical histograms
}

TEST(vision_Detector, LocalMaximaAreRankedAndPlateausCountOnce) {
  cv::Mat v = (cv::Mat_<float>(3, 5) << 0.1f, 0.9f, 0.1f, 0.0f, 0.0f,
                                        0.1f, 0.2f, 0.1f, 0.5f, 0.5f,
                                        0.0f, 0.0f, 0.0f, 0.1f, 0.3f);
  auto m = localMaxima(v, 5);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0], cv::Point(1, 0));
  EXPECT_EQ(m[1], cv::Point(3, 1));
  EXPECT_EQ(localMaxima(v, 1).size(), 1u);
}

TEST(vision_Detector, SegmentationGrowsOverTheSupportingCells) {
  // A 3 x 4 block of strong votes (0.8..1.0) among weak ones (0.1): Phi = 0.45 keeps the block.
  VoteMatrix vm;
  vm.stride_px = 10;
  vm.window_px = 20;
  vm.votes = cv::Mat(8, 10, CV_32F, cv::Scalar(0.1));
  vm.votes(cv::Rect(3, 2, 4, 3)).setTo(0.8);
  vm.votes.at<float>(3, 4) = 1.0f;
  cv::Rect seg = growSegment(vm, {4, 3}, 0.45, cv::Size(200, 200));
  // Windows (r 2..4, c 3..6): x 30..(60+20), y 20..(40+20).
  EXPECT_EQ(seg, cv::Rect(30, 20, 50, 40));
  // A high Phi stops at the peak window; a tiny Phi takes the whole matrix.
  EXPECT_EQ(growSegment(vm, {4, 3}, 0.95, cv::Size(200, 200)), cv::Rect(40, 30, 20, 20));
  EXPECT_EQ(growSegment(vm, {4, 3}, 0.05, cv::Size(200, 200)), cv::Rect(0, 0, 110, 90));
}

TEST(vision_Detector, IntegralImageBlocksEqualDirectSums) {
  cv::Mat l(30, 30, CV_16S);
  for (int y = 0; y < 30; ++y) for (int x = 0; x < 30; ++x) l.at<int16_t>(y, x) = static_cast<int16_t>((x * x + 3 * y) % 4);
  CooccurrenceLayout lay(4, 2);
  auto cells = computeCellHistograms(l, lay, 5);
  HistogramIntegralImage ii(cells);
  std::vector<float> blk(lay.bins());
  ii.block(1, 2, 4, 5, blk.data());
  // Anchors in rows 5..19, cols 10..24 (partners anywhere).
  EXPECT_EQ(blk, cooccurrenceCounts(l, lay, cv::Rect(10, 5, 15, 15)));
}

TEST(vision_Detector, IntegralSearchFindsAScaledObject) {
  const cv::Rect truth(40, 24, 72, 72);  // the object at 1.8 times its training size
  auto obj = trainPatch();
  cv::Mat s = scene(truth);
  cv::Mat labels = obj.quantize(s);
  IntegralSearchParams ip;
  ip.cell_px = 8;
  for (bool nine : {false, true}) {
    ip.nine_subwindows = nine;
    Hypothesis h = integralImageSearch(labels, obj, ip);
    const double overlap = (h.window & truth).area() / static_cast<double>((h.window | truth).area());
    // One histogram cannot tell a part with the same colour mix from the whole; the nine
    // subwindows fix the geometry (3.5.4), so only they must find the extent.
    if (nine) {
      EXPECT_GT(overlap, 0.6) << "window " << h.window;
    }
    EXPECT_TRUE(truth.contains(cv::Point(h.center())));
  }
}

TEST(vision_Detector, BadInputIsRefused) {
  auto obj = trainPatch();
  DetectionParams p;
  p.window_px = 30;  // not a multiple of the 20 px stride
  EXPECT_THROW(detectObject(scene({0, 0, 40, 40}), obj, p), Error);
  cv::Mat gray(50, 50, CV_8UC1, cv::Scalar(9));
  EXPECT_THROW(detectObject(gray, obj), Error);
  EXPECT_THROW(detectObject(cv::Mat(), obj), Error);
}

}  // namespace
}  // namespace apprentice::vision
