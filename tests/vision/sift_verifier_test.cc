// A real pair of photographs: OpenCV's box.png found in box_in_scene.png (both grayscale).
#include "host/vision/sift_verifier.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "host/vision/detector.h"
#include "host/vision/image_io.h"
#include "host/vision/object_model.h"
#include "common/error.h"

namespace apprentice::vision {
namespace {

const std::string kData = "/usr/share/doc/opencv-doc/examples/data/";

// The box's corners in box_in_scene.png (top-left, top-right, bottom-right, bottom-left of
// box.png's frame), checked by eye on 3x-6x zoomed crops with a 10 px grid. Only the top-left
// corner is visible; it reads (119, 161). The others are hidden (rice box on the right, the
// plastic bag bottom-left): they were placed where the traced visible edges (top edge up to
// x = 245, left edge down to y = 250, bottom edge from x = 130 to 268) meet, extended along
// the edge directions, and the quad through them was drawn over the image to confirm it runs
// on all three visible edges.
const std::array<cv::Point2d, 4> kSceneCorners = {{{119, 161}, {285, 175}, {268, 299}, {89, 273}}};

TEST(vision_SiftVerifier, BoxIsFoundVerifiedAndItsCornersMapped) {
  cv::Mat box = readImage(kData + "box.png"), scene = readImage(kData + "box_in_scene.png");
  ASSERT_EQ(box.channels(), 1);
  TrainOptions opt;
  opt.clusters = 40;
  auto obj = trainObject(box, cv::Mat(), "box", parseDescriptorSpec("gray"), opt);
  ASSERT_GT(obj.sift_keypoints.size(), 100u);
  // RFCH hypothesis: its centre lies inside the box.
  DetectionParams dp;
  auto det = detectObject(scene, obj, dp);
  std::vector<cv::Point2f> quad(kSceneCorners.begin(), kSceneCorners.end());
  const cv::Point2d c = det.hypotheses[0].center();
  EXPECT_GE(cv::pointPolygonTest(quad, cv::Point2f(c), false), 0) << "hypothesis centre " << c;
  // SIFT verification around the grown segment (enlarged, as a zoom-in would be).
  cv::Rect roi = det.hypotheses[0].segment;
  roi = cv::Rect(roi.x - roi.width, roi.y - roi.height, 3 * roi.width, 3 * roi.height) & cv::Rect(cv::Point(), scene.size());
  auto v = verifySift(obj, scene, roi);
  EXPECT_TRUE(v.recognized);
  EXPECT_GE(v.matches, v.required);
  EXPECT_EQ(v.required, static_cast<int>(std::ceil(obj.sift_keypoints.size() / 20.0)));
  ASSERT_TRUE(v.has_homography);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(cv::norm(v.corners[i] - kSceneCorners[i]), 5.0)
        << "corner " << i << " mapped to " << v.corners[i] << ", hand-checked " << kSceneCorners[i];
  }
}

TEST(vision_SiftVerifier, AnotherObjectIsNotRecognized) {
  cv::Mat box = readImage(kData + "box.png");
  cv::Mat other = readImage(kData + "graf1.png");
  cv::Mat small;
  cv::resize(other, small, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  TrainOptions opt;
  opt.clusters = 16;
  auto obj = trainObject(box, cv::Mat(), "box", parseDescriptorSpec("gray"), opt);
  auto v = verifySift(obj, small);
  EXPECT_FALSE(v.recognized);
  EXPECT_LT(v.matches, v.required);
}

TEST(vision_PoseFromHomography, RecoversAKnownPlanarPose) {
  CameraIntrinsics K{500, 480, 160, 100};
  // Face pose: 30 deg about y, 10 deg about x, 0.6 m ahead.
  Eigen::Matrix3d R = (Eigen::AngleAxisd(0.5236, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(0.1745, Eigen::Vector3d::UnitX())).toRotationMatrix();
  Eigen::Vector3d t(0.05, -0.02, 0.6);
  const double mpp = 0.0005;              // 0.5 mm per training pixel
  const cv::Point2d origin(100, 60);      // face origin in the training image
  Eigen::Matrix3d Km, A, H0;
  Km << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1;
  A << 1 / mpp, 0, origin.x, 0, 1 / mpp, origin.y, 0, 0, 1;
  H0.col(0) = R.col(0); H0.col(1) = R.col(1); H0.col(2) = t;
  Eigen::Matrix3d H = Km * H0 * A.inverse() * 3.7;  // any scale
  cv::Matx33d Hc;
  for (int r = 0; r < 3; ++r) for (int c = 0; c < 3; ++c) Hc(r, c) = H(r, c);
  auto pose = poseFromHomography(Hc, K, mpp, origin);
  EXPECT_LT((pose.R_camera_face - R).norm(), 1e-6);
  EXPECT_LT((pose.t_camera_face_m - t).norm(), 1e-6);
  // A negative scale gives the same pose (the face must be in front).
  auto again = poseFromHomography(Hc * -1.0, K, mpp, origin);
  EXPECT_LT((again.t_camera_face_m - t).norm(), 1e-6);
  EXPECT_THROW(poseFromHomography(Hc, K, 0.0, origin), Error);
  EXPECT_THROW(poseFromHomography(cv::Matx33d::zeros(), K, mpp, origin), Error);
}

}  // namespace
}  // namespace apprentice::vision
