#include "host/vision/image_io.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "host/vision/camera.h"

namespace apprentice::vision {
namespace {

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

void expectError(const std::string& path, const std::string& needle) {
  try {
    readImage(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(vision_ImageIo, BadImagesAreRefusedWithTheirPath) {
  expectError("/nonexistent/x.png", "/nonexistent/x.png");
  { std::ofstream f(tmp("vision_empty.png")); }
  expectError(tmp("vision_empty.png"), "empty");
  { std::ofstream f(tmp("vision_text.png")); f << "no image here"; }
  expectError(tmp("vision_text.png"), "not a readable image");
  cv::imwrite(tmp("vision_one.png"), cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)));
  expectError(tmp("vision_one.png"), "1x1");
  cv::imwrite(tmp("vision_huge.png"), cv::Mat(12, 9000, CV_8UC1, cv::Scalar(0)));
  expectError(tmp("vision_huge.png"), "larger than");
  cv::imwrite(tmp("vision_ok.png"), cv::Mat(20, 30, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::Mat ok = readImage(tmp("vision_ok.png"));
  EXPECT_EQ(ok.size(), cv::Size(30, 20));
  EXPECT_EQ(ok.channels(), 3);
}

TEST(vision_ImageIo, WriteImageNamesBadExtensions) {
  EXPECT_THROW(writeImage(tmp("vision_noext"), cv::Mat(4, 4, CV_8UC1)), Error);
  EXPECT_THROW(writeImage(tmp("vision_x.unknownext"), cv::Mat(4, 4, CV_8UC1)), Error);
}

TEST(vision_Camera, ImageFolderReplaysImagesInNameOrder) {
  const std::string dir = tmp("vision_cam_folder");
  std::filesystem::create_directories(dir);
  cv::imwrite(dir + "/b.png", cv::Mat(10, 12, CV_8UC3, cv::Scalar(2, 2, 2)));
  cv::imwrite(dir + "/a.png", cv::Mat(10, 12, CV_8UC3, cv::Scalar(1, 1, 1)));
  auto cam = openCamera(dir);
  cv::Mat f;
  ASSERT_TRUE(cam->grab(f));
  EXPECT_EQ(f.at<cv::Vec3b>(0, 0)[0], 1);
  ASSERT_TRUE(cam->grab(f));
  EXPECT_EQ(f.at<cv::Vec3b>(0, 0)[0], 2);
  EXPECT_FALSE(cam->grab(f));
  EXPECT_THROW(openCamera(tmp("vision_no_such_camera.avi")), Error);
  std::filesystem::create_directories(tmp("vision_empty_folder"));
  EXPECT_THROW(ImageFolderCamera(tmp("vision_empty_folder")), Error);
}

}  // namespace
}  // namespace apprentice::vision
