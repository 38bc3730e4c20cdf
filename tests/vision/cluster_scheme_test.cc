#include "host/vision/cluster_scheme.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/error.h"

namespace apprentice::vision {
namespace {

// A 2-D descriptor image with three well separated colours.
cv::Mat threeBlobs() {
  cv::Mat d(30, 30, CV_32FC2);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 30; ++x) {
      const float j = static_cast<float>((x * 7 + y * 3) % 5) - 2.0f;  // +-2 jitter
      cv::Vec2f c = x < 10 ? cv::Vec2f(20, 20) : x < 20 ? cv::Vec2f(120, 40) : cv::Vec2f(200, 220);
      d.at<cv::Vec2f>(y, x) = c + cv::Vec2f(j, -j);
    }
  return d;
}

TEST(vision_ClusterScheme, KMeansFindsTheThreeColoursAndQuantizesByThem) {
  cv::Mat d = threeBlobs();
  // alpha = 3: the +-2 jitter reaches 2.83 from the centre, 1.67 times the mean distance
  // 1.2 * sqrt(2) = 1.70.
  auto s = ClusterScheme::train({d}, {}, 3, 3.0, 7);
  ASSERT_EQ(s.clusters(), 3);
  ASSERT_EQ(s.dims(), 2);
  cv::Mat q = s.quantize(d);
  // On all cores, in stripes of pixels: the same labels.
  EXPECT_EQ(cv::countNonZero(s.quantize(d, cv::Mat(), true) != q), 0);
  // Each vertical band is one label, the three labels differ.
  const int a = q.at<int16_t>(5, 5), b = q.at<int16_t>(5, 15), c = q.at<int16_t>(5, 25);
  EXPECT_NE(a, b); EXPECT_NE(b, c); EXPECT_NE(a, c);
  for (int y = 0; y < 30; ++y) {
    EXPECT_EQ(q.at<int16_t>(y, 3), a);
    EXPECT_EQ(q.at<int16_t>(y, 13), b);
    EXPECT_EQ(q.at<int16_t>(y, 27), c);
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.averageDistance()[k], 1.2f * std::sqrt(2.0f), 0.01f);
}

TEST(vision_ClusterScheme, PixelsFartherThanAlphaTimesAverageAreBackground) {
  cv::Mat d = threeBlobs();
  auto s = ClusterScheme::train({d}, {}, 3, 1.5, 7);
  cv::Mat probe(1, 3, CV_32FC2);
  probe.at<cv::Vec2f>(0, 0) = cv::Vec2f(20, 20);    // a centre: kept
  probe.at<cv::Vec2f>(0, 1) = cv::Vec2f(70, 130);   // far from all: background
  probe.at<cv::Vec2f>(0, 2) = cv::Vec2f(200, 200);  // 20 away from (200, 220): background
  cv::Mat q = s.quantize(probe);
  EXPECT_GE(q.at<int16_t>(0, 0), 0);
  EXPECT_EQ(q.at<int16_t>(0, 1), kBackgroundLabel);
  EXPECT_EQ(q.at<int16_t>(0, 2), kBackgroundLabel);
  // A huge alpha keeps everything.
  ClusterScheme wide(s.centers().clone(), s.averageDistance(), 1000.0);
  EXPECT_GE(wide.quantize(probe).at<int16_t>(0, 1), 0);
}

TEST(vision_ClusterScheme, MaskLimitsTrainingAndSharedSchemeSpansObjects) {
  cv::Mat d = threeBlobs();
  cv::Mat mask(30, 30, CV_8U, cv::Scalar(0));
  mask(cv::Rect(0, 0, 10, 30)).setTo(255);
  auto s = ClusterScheme::train({d}, {mask}, 2, 1.5, 3);
  cv::Mat q = s.quantize(d);
  EXPECT_EQ(q.at<int16_t>(4, 25), kBackgroundLabel);  // colour never seen in training
  EXPECT_GE(q.at<int16_t>(4, 4), 0);
  // Shared scheme over two "objects": both colours are captured.
  cv::Mat mask2(30, 30, CV_8U, cv::Scalar(0));
  mask2(cv::Rect(20, 0, 10, 30)).setTo(255);
  auto shared = ClusterScheme::train({d, d}, {mask, mask2}, 4, 1.5, 3);
  cv::Mat qs = shared.quantize(d);
  EXPECT_GE(qs.at<int16_t>(4, 25), 0);
  EXPECT_GE(qs.at<int16_t>(4, 4), 0);
}

TEST(vision_ClusterScheme, ProtoRoundTripAndBadInput) {
  auto s = ClusterScheme::train({threeBlobs()}, {}, 3, 1.5, 7);
  ClusterCentres p;
  s.toProto(&p);
  auto t = ClusterScheme::fromProto(p);
  EXPECT_EQ(cv::countNonZero(t.quantize(threeBlobs()) != s.quantize(threeBlobs())), 0);
  p.mutable_centers()->RemoveLast();
  EXPECT_THROW(ClusterScheme::fromProto(p), Error);
  EXPECT_THROW(ClusterScheme::train({threeBlobs()}, {}, 5000, 1.5, 1), Error);
  cv::Mat tiny(2, 2, CV_32FC2, cv::Scalar(1, 1));
  EXPECT_THROW(ClusterScheme::train({tiny}, {}, 10, 1.5, 1), Error);  // fewer pixels than N
  cv::Mat wrong(4, 4, CV_32FC3);
  EXPECT_THROW(s.quantize(wrong), Error);
}

}  // namespace
}  // namespace apprentice::vision
