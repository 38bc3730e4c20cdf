#include "host/vision/object_model.h"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/files.h"

namespace apprentice::vision {
namespace {

cv::Mat colourful() {
  cv::Mat m(40, 48, CV_8UC3);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<cv::Vec3b>(y, x) = cv::Vec3b(uint8_t(x * 5), uint8_t(y * 6), uint8_t(255 - x * 3));
  return m;
}

TEST(vision_ObjectModel, TrainSaveLoadKeepsEverything) {
  TrainOptions opt;
  opt.clusters = 12;
  opt.with_sift = false;
  cv::Mat mask(40, 48, CV_8U, cv::Scalar(0));
  mask(cv::Rect(4, 6, 30, 20)).setTo(255);
  auto o = trainObject(colourful(), mask, "thing", parseDescriptorSpec("4d"), opt);
  EXPECT_EQ(o.box, cv::Rect(4, 6, 30, 20));
  EXPECT_EQ(o.scheme.clusters(), 12);
  EXPECT_EQ(o.histogram.size(), 12u * 13u / 2u);
  double s = 0;
  for (float v : o.histogram) s += v;
  EXPECT_NEAR(s, 1.0, 1e-5);
  ASSERT_EQ(o.sub_histograms.size(), 9u);
  const std::string path = ::testing::TempDir() + "/vision_model_test.pb";
  saveObject(path, o);
  auto back = loadObject(path);
  EXPECT_EQ(back.name, "thing");
  EXPECT_EQ(back.spec.channels, o.spec.channels);
  EXPECT_EQ(back.histogram, o.histogram);
  EXPECT_EQ(back.d_max_px, 10);
  EXPECT_EQ(cv::countNonZero(back.quantize(colourful()) != o.quantize(colourful())), 0);
}

TEST(vision_ObjectModel, BadModelsGiveClearErrors) {
  TrainOptions opt;
  opt.clusters = 6;
  opt.with_sift = false;
  auto m = toProto(trainObject(colourful(), cv::Mat(), "thing", parseDescriptorSpec("cch"), opt));
  auto expectError = [](const ObjectModel& bad, const std::string& needle) {
    try {
      fromProto(bad);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  ObjectModel bad = m;
  bad.mutable_histogram()->RemoveLast();
  expectError(bad, "histogram");
  bad = m;
  bad.clear_channels();
  expectError(bad, "channels");
  bad = m;
  bad.mutable_clusters()->set_dims(3);
  expectError(bad, "clusters");
  bad = m;
  bad.set_box_w_px(10000);
  expectError(bad, "box");
  bad = m;
  bad.mutable_channels(0)->set_kind(static_cast<DescriptorChannelSpec::Kind>(9));
  expectError(bad, "kind");
  // A file that is not a model at all.
  const std::string path = ::testing::TempDir() + "/vision_not_a_model.pb";
  { std::ofstream f(path); f << "this is not protobuf \xff\xff\xff"; }
  EXPECT_THROW(loadObject(path), Error);
  EXPECT_THROW(loadObject("/nonexistent/model.pb"), Error);
}

TEST(vision_ObjectModel, TrainingRefusesUnusableInput) {
  TrainOptions opt;
  opt.clusters = 6;
  opt.with_sift = false;
  const auto spec = parseDescriptorSpec("cch");
  EXPECT_THROW(trainObject(cv::Mat(), cv::Mat(), "x", spec, opt), Error);
  EXPECT_THROW(trainObject(cv::Mat(1, 1, CV_8UC3), cv::Mat(), "x", spec, opt), Error);
  EXPECT_THROW(trainObject(colourful(), cv::Mat(10, 10, CV_8U, cv::Scalar(255)), "x", spec, opt), Error);
  EXPECT_THROW(trainObject(colourful(), cv::Mat(40, 48, CV_8U, cv::Scalar(0)), "x", spec, opt), Error);  // empty mask
  cv::Mat gray(40, 48, CV_8UC1, cv::Scalar(100));
  EXPECT_THROW(trainObject(gray, cv::Mat(), "x", spec, opt), Error);
}

}  // namespace
}  // namespace apprentice::vision
