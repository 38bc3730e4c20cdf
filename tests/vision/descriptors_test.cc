#include "host/vision/descriptors.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace apprentice::vision {
namespace {

TEST(vision_Descriptors, MethodNamesHaveTheTableDimensions) {
  EXPECT_EQ(parseDescriptorSpec("color-histogram").channels.size(), 2u);
  EXPECT_EQ(parseDescriptorSpec("color-histogram").default_d_max_px, 0);
  EXPECT_EQ(parseDescriptorSpec("cch").channels.size(), 2u);
  EXPECT_EQ(parseDescriptorSpec("4d").channels.size(), 4u);
  EXPECT_EQ(parseDescriptorSpec("5d-gradient").channels.size(), 5u);
  EXPECT_EQ(parseDescriptorSpec("5d-laplacian").channels.size(), 5u);
  EXPECT_EQ(parseDescriptorSpec("6d").channels.size(), 6u);
  EXPECT_EQ(parseDescriptorSpec("10d").channels.size(), 10u);
  EXPECT_EQ(parseDescriptorSpec("10d").default_clusters, 130);
  EXPECT_TRUE(parseDescriptorSpec("6d").needsColor());
  EXPECT_FALSE(parseDescriptorSpec("gray").needsColor());
}

TEST(vision_Descriptors, ChannelListParsesAndBadTokensAreNamed) {
  auto s = parseDescriptorSpec("r,grad-rg@2,lap-i@4");
  ASSERT_EQ(s.channels.size(), 4u);
  EXPECT_EQ(s.channels[1].kind, DescriptorChannel::Kind::kGradientMagnitude);
  EXPECT_EQ(s.channels[2].source, DescriptorChannel::Source::kG);
  EXPECT_DOUBLE_EQ(s.channels[3].sigma_px, 4.0);
  try {
    parseDescriptorSpec("r,bogus@2");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos);
  }
  EXPECT_THROW(parseDescriptorSpec("grad-i"), Error);      // no scale
  EXPECT_THROW(parseDescriptorSpec("grad-i@-1"), Error);   // bad scale
  EXPECT_THROW(parseDescriptorSpec(""), Error);
}

TEST(vision_Descriptors, NormalizedColorIsKnownOnUniformPatches) {
  // Left half pure red, right half grey: r = 255, g = 0 and r = g = 255/3.
  cv::Mat img(16, 16, CV_8UC3, cv::Scalar(100, 100, 100));
  img(cv::Rect(0, 0, 8, 16)).setTo(cv::Scalar(0, 0, 200));
  cv::Mat d = computeDescriptors(img, parseDescriptorSpec("cch"));
  ASSERT_EQ(d.type(), CV_32FC2);
  EXPECT_NEAR(d.at<cv::Vec2f>(5, 2)[0], 255.0f, 1e-3);
  EXPECT_NEAR(d.at<cv::Vec2f>(5, 2)[1], 0.0f, 1e-3);
  EXPECT_NEAR(d.at<cv::Vec2f>(5, 12)[0], 85.0f, 1e-3);
  EXPECT_NEAR(d.at<cv::Vec2f>(5, 12)[1], 85.0f, 1e-3);
  // Normalized colour ignores brightness (3.3.1): a darker red gives the same r, g.
  cv::Mat dark = img * 0.5;
  cv::Mat dd = computeDescriptors(dark, parseDescriptorSpec("cch"));
  EXPECT_NEAR(dd.at<cv::Vec2f>(5, 2)[0], 255.0f, 1e-3);
}

TEST(vision_Descriptors, GradientPeaksAtTheEdgeAndLaplacianChangesSign) {
  cv::Mat img(32, 32, CV_8UC1, cv::Scalar(50));
  img(cv::Rect(16, 0, 16, 32)).setTo(200);
  cv::Mat d = computeDescriptors(img, parseDescriptorSpec("grad-i@2,lap-i@2"));
  ASSERT_EQ(d.channels(), 2);
  auto g = [&](int x) { return d.at<cv::Vec2f>(16, x)[0]; };
  auto l = [&](int x) { return d.at<cv::Vec2f>(16, x)[1]; };
  EXPECT_GT(g(15), 50.0f);            // strong at the step
  EXPECT_LT(g(2), 1.0f);              // flat far away
  EXPECT_GT(g(15), g(10));
  EXPECT_GT(l(13), 127.5f + 5);       // dark side of a rising edge: positive Laplacian
  EXPECT_LT(l(18), 127.5f - 5);       // bright side: negative
  EXPECT_NEAR(l(2), 127.5f, 0.5f);    // flat: zero Laplacian maps to the mid value
  double mn, mx;
  cv::minMaxLoc(d.reshape(1), &mn, &mx);
  EXPECT_GE(mn, 0.0);
  EXPECT_LE(mx, 255.0);
}

TEST(vision_Descriptors, GrayscaleImageRefusedWhereColourIsNeeded) {
  cv::Mat gray(16, 16, CV_8UC1, cv::Scalar(80));
  EXPECT_THROW(computeDescriptors(gray, parseDescriptorSpec("6d")), Error);
  cv::Mat gray3(16, 16, CV_8UC3, cv::Scalar(80, 80, 80));
  EXPECT_TRUE(isGrayscale(gray3));
  EXPECT_THROW(computeDescriptors(gray3, parseDescriptorSpec("cch")), Error);
  EXPECT_NO_THROW(computeDescriptors(gray, parseDescriptorSpec("gray")));
  EXPECT_THROW(computeDescriptors(cv::Mat(), parseDescriptorSpec("gray")), Error);
  cv::Mat f(8, 8, CV_32FC3);
  EXPECT_THROW(computeDescriptors(f, parseDescriptorSpec("gray")), Error);
}

}  // namespace
}  // namespace apprentice::vision
