#include "host/vision/sift_verifier.h"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "host/vision/object_model.h"

namespace apprentice::vision {
namespace {

cv::Mat toGray(const cv::Mat& image) {
  cv::Mat g;
  if (image.channels() == 1) g = image;
  else cv::cvtColor(image, g, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  if (g.depth() != CV_8U) throw Error("SIFT: image is not 8-bit");
  return g;
}

}  // namespace

void extractSift(const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>& kps, cv::Mat& desc) {
  if (image.empty()) throw Error("SIFT: empty image");
  auto sift = cv::SIFT::create();
  cv::Mat m;
  if (!mask.empty()) m = mask > 0;
  sift->detectAndCompute(toGray(image), m, kps, desc);
  if (desc.empty()) desc = cv::Mat(0, 128, CV_32F);
}

Verification verifySift(const LearnedObject& object, const cv::Mat& scene, cv::Rect roi, const VerificationParams& p) {
  Verification v;
  v.training_features = static_cast<int>(object.sift_keypoints.size());
  v.required = std::max(p.min_matches, static_cast<int>(std::ceil(p.feature_fraction * v.training_features)));
  if (v.training_features == 0) return v;
  cv::Mat mask;
  if (roi.area() > 0) {
    mask = cv::Mat(scene.size(), CV_8U, cv::Scalar(0));
    mask(roi & cv::Rect(cv::Point(), scene.size())).setTo(255);
  }
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  extractSift(scene, mask, kps, desc);
  if (kps.size() < 2) return v;
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(object.sift_descriptors, desc, knn, 2);
  std::vector<cv::Point2f> src, dst;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= p.ratio * m[1].distance) continue;
    src.push_back(object.sift_keypoints[m[0].queryIdx].pt);
    dst.push_back(kps[m[0].trainIdx].pt);
  }
  v.matches = static_cast<int>(src.size());
  if (v.matches >= 4) {
    std::vector<uint8_t> inl;
    cv::Mat H = cv::findHomography(src, dst, cv::RANSAC, p.ransac_px, inl, 2000, 0.995);
    if (!H.empty()) {
      v.has_homography = true;
      v.homography = cv::Matx33d(H);
      v.inliers = cv::countNonZero(inl);
      const double w = object.train_size.width, h = object.train_size.height;
      std::vector<cv::Point2d> c = {{0, 0}, {w, 0}, {w, h}, {0, h}}, out;
      cv::perspectiveTransform(c, out, H);
      for (int i = 0; i < 4; ++i) v.corners[i] = out[i];
    }
  }
  v.recognized = v.has_homography && v.matches >= v.required && v.inliers >= p.min_matches;
  return v;
}

PlanarPose poseFromHomography(const cv::Matx33d& H, const CameraIntrinsics& cam, double mpp, cv::Point2d origin) {
  if (!(mpp > 0)) throw Error("pose from homography: metres_per_pixel must be > 0");
  if (!(cam.fx > 0) || !(cam.fy > 0)) throw Error("pose from homography: fx, fy must be > 0");
  Eigen::Matrix3d Hm, K, A;
  for (int r = 0; r < 3; ++r) for (int c = 0; c < 3; ++c) Hm(r, c) = H(r, c);
  K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
  // A: face metres (X, Y, 1) -> training pixels (u, v, 1).
  A << 1.0 / mpp, 0, origin.x, 0, 1.0 / mpp, origin.y, 0, 0, 1;
  Eigen::Matrix3d M = K.inverse() * Hm * A;
  const double n1 = M.col(0).norm(), n2 = M.col(1).norm();
  if (!(n1 > 1e-12) || !(n2 > 1e-12) || !std::isfinite(n1 + n2)) throw Error("pose from homography: degenerate homography");
  double s = 2.0 / (n1 + n2);
  if (M(2, 2) * s < 0) s = -s;  // the face origin must lie in front of the camera
  Eigen::Matrix3d R;
  R.col(0) = s * M.col(0);
  R.col(1) = s * M.col(1);
  R.col(2) = R.col(0).cross(R.col(1));
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d Rn = svd.matrixU() * svd.matrixV().transpose();
  if (Rn.determinant() < 0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) *= -1;
    Rn = U * svd.matrixV().transpose();
  }
  PlanarPose pose;
  pose.R_camera_face = Rn;
  pose.t_camera_face_m = s * M.col(2);
  return pose;
}

}  // namespace apprentice::vision
