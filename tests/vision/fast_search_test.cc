// The fast search paths against the reference ones: the nearest-centre
// kernels of every vector width, the compact pair counter and the streamed per-object vote
// matrix.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "common/error.h"
#include "host/vision/cluster_scheme.h"
#include "host/vision/cooccurrence_histogram.h"
#include "host/vision/detector.h"

namespace apprentice::vision {
namespace {

cv::Mat randomRows(int rows, int dims, uint32_t seed) {
  cv::Mat x(rows, dims, CV_32F);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 255.0f);
  for (int i = 0; i < rows * dims; ++i) x.ptr<float>()[i] = u(rng);
  return x;
}

// Labels with blobs, texture and background, N labels.
cv::Mat randomLabels(cv::Size size, int n, uint32_t seed, double background = 0.4) {
  cv::Mat l(size, CV_16S);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> lab(0, n - 1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      // Patches of 6x6 px share a label half of the time, so pairs repeat bins.
      const bool patch = ((x / 6 + y / 6) % 2) == 0;
      const int v = patch ? (x / 6 * 7 + y / 6 * 3) % n : lab(rng);
      l.at<int16_t>(y, x) = u(rng) < background ? kBackgroundLabel : static_cast<int16_t>(v);
    }
  return l;
}

TEST(vision_FastSearch, NearestCentreKernelsAgreeBitForBit) {
  const int top = detail::nearestCentreSimdLevel();
  ASSERT_GE(top, 0);
  // The specialized dimensions and two generic ones; N not a multiple of any vector width;
  // M not a multiple of 16.
  for (int dims : {2, 3, 6, 7, 10, 16}) {
    for (int n : {1, 5, 37, 130}) {
      cv::Mat centers = randomRows(n, dims, 11 + dims * 100 + n);
      cv::Mat x = randomRows(1001, dims, 7 + dims);
      // Points on a centre and duplicated centres: ties go to the lower index everywhere.
      centers.row(0).copyTo(x.row(3));
      if (n > 2) centers.row(1).copyTo(centers.row(n - 1));
      if (n > 2) centers.row(1).copyTo(x.row(4));
      std::vector<int> l0, l;
      std::vector<float> d0, d;
      detail::nearestCentres(x, centers, 0, l0, d0);
      // The reference itself: brute force in double.
      for (int i = 0; i < x.rows; i += 97) {
        double best = 1e300;
        for (int k = 0; k < n; ++k) best = std::min(best, cv::norm(x.row(i), centers.row(k), cv::NORM_L2SQR));
        EXPECT_NEAR(d0[i], best, 1e-3 * (1 + best));
        EXPECT_NEAR(cv::norm(x.row(i), centers.row(l0[i]), cv::NORM_L2SQR), best, 1e-3 * (1 + best));
      }
      EXPECT_EQ(l0[3], 0);
      if (n > 2) {
        EXPECT_EQ(l0[4], 1);
      }
      for (int level = 1; level <= top; ++level) {
        detail::nearestCentres(x, centers, level, l, d);
        EXPECT_EQ(l, l0) << "level " << level << " dims " << dims << " n " << n;
        EXPECT_EQ(d, d0) << "level " << level << " dims " << dims << " n " << n;
      }
    }
  }
  std::vector<int> l;
  std::vector<float> d;
  EXPECT_THROW(detail::nearestCentres(randomRows(3, 2, 1), randomRows(3, 2, 2), top + 1, l, d), Error);
  EXPECT_THROW(detail::nearestCentres(randomRows(3, 2, 1), randomRows(3, 3, 2), 0, l, d), Error);
}

TEST(vision_FastSearch, CompactCounterEqualsTheFullHistogram) {
  const int n = 9;
  for (int d_max : {0, 1, 4, 10}) {
    CooccurrenceLayout lay(n, d_max);
    cv::Mat l = randomLabels({53, 41}, n, 3 + d_max);
    std::vector<int> keep;
    for (int b = 0; b < lay.bins(); b += 3) keep.push_back(b);  // a third of the bins
    CompactPairCounter counter(l, lay, keep);
    ASSERT_EQ(counter.compactBins(), static_cast<int>(keep.size()) + 1);
    // Rectangles inside, across the border and partly outside the image.
    for (cv::Rect r : {cv::Rect(0, 0, 53, 41), cv::Rect(5, 7, 11, 11), cv::Rect(45, 30, 20, 20), cv::Rect(0, 33, 8, 8)}) {
      const auto full = cooccurrenceCounts(l, lay, r);
      std::vector<float> c(counter.compactBins());
      const double total = counter.count(r, c.data());
      double full_total = 0, rest = 0;
      for (int b = 0; b < lay.bins(); ++b) full_total += full[b];
      for (size_t i = 0; i < keep.size(); ++i) EXPECT_EQ(c[i], full[keep[i]]) << "d_max " << d_max << " bin " << keep[i];
      for (int b = 0; b < lay.bins(); ++b)
        if (std::find(keep.begin(), keep.end(), b) == keep.end()) rest += full[b];
      EXPECT_EQ(c.back(), rest) << "d_max " << d_max;
      EXPECT_EQ(total, full_total) << "d_max " << d_max;
    }
  }
  CooccurrenceLayout lay(3, 2);
  cv::Mat l = randomLabels({10, 10}, 3, 1);
  EXPECT_THROW(CompactPairCounter(l, lay, {2, 1}), Error);   // not ascending
  EXPECT_THROW(CompactPairCounter(l, lay, {0, lay.bins()}), Error);
  EXPECT_THROW(CompactPairCounter(cv::Mat(4, 4, CV_32F), lay, {0}), Error);
}

TEST(vision_FastSearch, CompactCounterDoesNotOverflowOnALargeUniformCell) {
  // One label everywhere: every pair of a 90x90 cell (8100 anchors x 159 offsets, about 1.3
  // million pairs, most in one bin) lands in bin (0, 0), far beyond 16-bit counters.
  CooccurrenceLayout lay(2, 10);
  cv::Mat l(90, 90, CV_16S, cv::Scalar(0));
  CompactPairCounter counter(l, lay, {lay.bin(0, 0)});
  std::vector<float> c(2);
  counter.count(cv::Rect(0, 0, 90, 90), c.data());
  EXPECT_EQ(c[0], cooccurrenceCounts(l, lay)[lay.bin(0, 0)]);
  EXPECT_GT(c[0], 1.0e6);
}

TEST(vision_FastSearch, StreamedObjectVotesEqualTheCellHistogramVotes) {
  const int n = 12;
  // An object histogram with some bins empty, from a labelled patch.
  for (int d_max : {0, 3, 10}) {
    CooccurrenceLayout lay(n, d_max);
    auto obj = cooccurrenceCounts(randomLabels({30, 30}, n, 99, 0.0), lay);
    for (size_t b = 0; b < obj.size(); b += 4) obj[b] = 0;
    normalizeHistogram(obj);
    // Image sizes with partial cells and one smaller than a window.
    for (cv::Size size : {cv::Size(97, 61), cv::Size(320, 200), cv::Size(25, 17)}) {
      cv::Mat l = randomLabels(size, n, size.width + d_max);
      for (auto [window, stride] : {std::pair{20, 10}, std::pair{30, 15}, std::pair{30, 10}, std::pair{40, 20}}) {
        for (Similarity sim : {Similarity::kIntersection, Similarity::kChiSquare}) {
          DetectionParams p;
          p.window_px = window;
          p.stride_px = stride;
          p.similarity = sim;
          const VoteMatrix ref = computeVoteMatrix(computeCellHistograms(l, lay, stride), obj, p, size);
          EXPECT_GT(cv::norm(ref.votes, cv::NORM_INF), 0.01);  // not trivially zero
          // Every vector width of the vote kernels.
          for (int level = 0; level <= detail::nearestCentreSimdLevel(); ++level) {
            detail::setSearchSimdLevel(level);
            const VoteMatrix fast = computeObjectVoteMatrix(l, lay, obj, p);
            ASSERT_EQ(fast.votes.size(), ref.votes.size());
            EXPECT_EQ(fast.window_px, window);
            EXPECT_EQ(fast.stride_px, stride);
            EXPECT_LE(cv::norm(fast.votes, ref.votes, cv::NORM_INF), 1e-6) << "size " << size << " window " << window
                                                                             << " stride " << stride << " d_max " << d_max
                                                                             << " simd " << level;
          }
          detail::setSearchSimdLevel(-1);
        }
      }
    }
  }
  EXPECT_THROW(detail::setSearchSimdLevel(detail::nearestCentreSimdLevel() + 1), Error);
  CooccurrenceLayout lay(n, 2);
  std::vector<float> obj(lay.bins(), 1.0f / lay.bins());
  DetectionParams bad;
  bad.window_px = 30;
  bad.stride_px = 20;
  EXPECT_THROW(computeObjectVoteMatrix(randomLabels({50, 50}, n, 1), lay, obj, bad), Error);
  EXPECT_THROW(computeObjectVoteMatrix(randomLabels({50, 50}, n, 1), lay, std::vector<float>(3, 0.3f), DetectionParams{}), Error);
  EXPECT_THROW(computeObjectVoteMatrix(cv::Mat(), lay, obj, DetectionParams{}), Error);
  // N = 1000 with every bin in the object on an 8000 px wide image: 2 x 1000 cells of 500501
  // counts would be 4 GB; refused with an error instead of an allocation failure.
  CooccurrenceLayout big(1000, 2);
  std::vector<float> all(big.bins(), 1.0f / big.bins());
  DetectionParams fine;
  fine.window_px = 16;
  fine.stride_px = 8;
  EXPECT_THROW(computeObjectVoteMatrix(cv::Mat(8, 8000, CV_16S, cv::Scalar(0)), big, all, fine), Error);
}

// Two objects of two colours each on a scene of three other colours.
cv::Mat twoColourPatch(cv::Vec3b a, cv::Vec3b b) {
  cv::Mat o(30, 30, CV_8UC3, cv::Scalar(a));
  o(cv::Rect(0, 15, 30, 15)).setTo(cv::Scalar(b));
  return o;
}

TEST(vision_FastSearch, SharedSchemeSearchFindsEachObjectWithTheReferenceVotes) {
  const cv::Mat o1 = twoColourPatch({20, 20, 200}, {20, 200, 20}), o2 = twoColourPatch({200, 30, 30}, {30, 30, 30});
  cv::Mat s(100, 160, CV_8UC3);
  std::mt19937 rng(3);
  const cv::Vec3b others[3] = {{20, 200, 200}, {200, 20, 200}, {200, 200, 20}};
  for (int y = 0; y < s.rows; y += 5)
    for (int x = 0; x < s.cols; x += 5) s(cv::Rect(x, y, 5, 5)).setTo(cv::Scalar(others[rng() % 3]));
  const cv::Rect at1(20, 40, 30, 30), at2(110, 10, 30, 30);
  o1.copyTo(s(at1));
  o2.copyTo(s(at2));
  TrainOptions opt;
  opt.clusters = 8;
  opt.d_max_px = 4;
  opt.with_sift = false;
  auto objs = trainObjectsShared({o1, o2}, {}, {"one", "two"}, parseDescriptorSpec("cch"), opt);
  DetectionParams p;
  p.window_px = 20;
  p.stride_px = 10;
  auto ds = detectObjectsShared(s, objs, p);
  ASSERT_EQ(ds.size(), 2u);
  EXPECT_TRUE(at1.contains(cv::Point(ds[0].hypotheses.at(0).center())));
  EXPECT_TRUE(at2.contains(cv::Point(ds[1].hypotheses.at(0).center())));
  const CellHistograms cells = computeCellHistograms(ds[0].labels, objs[0].layout(), p.stride_px);
  for (size_t i = 0; i < 2; ++i)
    EXPECT_LE(cv::norm(ds[i].vote_matrix.votes, computeVoteMatrix(cells, objs[i].histogram, p, s.size()).votes, cv::NORM_INF), 1e-6);
  // On all cores: the same cell counts and the same votes, exactly.
  const CellHistograms on_all = computeCellHistograms(ds[0].labels, objs[0].layout(), p.stride_px, true);
  EXPECT_EQ(on_all.counts, cells.counts);
  EXPECT_EQ(on_all.totals, cells.totals);
  auto dp = detectObjectsShared(s, objs, p, true);
  ASSERT_EQ(dp.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(cv::norm(dp[i].vote_matrix.votes, ds[i].vote_matrix.votes, cv::NORM_INF), 0.0);
    EXPECT_EQ(dp[i].hypotheses.at(0).window, ds[i].hypotheses.at(0).window);
  }
}

}  // namespace
}  // namespace apprentice::vision
