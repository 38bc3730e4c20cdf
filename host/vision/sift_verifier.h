// Hypothesis verification and planar pose (thesis 6.3.3, 5.3.1): SIFT matching against the
// training features, recognized when the matches exceed a fraction (1/20, 6.5.1) of the
// training features; homography with RANSAC and the face's pose from it.
#pragma once
#include <array>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

namespace apprentice::vision {

struct LearnedObject;

/// SIFT keypoints and descriptors (OpenCV's SIFT) of an image where mask is non-zero.
/// Throws Error on an empty image.
void extractSift(const cv::Mat& image, const cv::Mat& mask, std::vector<cv::KeyPoint>& keypoints,
                 cv::Mat& descriptors);

struct VerificationParams {
  double ratio = 0.75;               ///< Lowe's ratio test
  double feature_fraction = 1.0 / 20;  ///< matches needed per training feature (6.5.1)
  int min_matches = 4;               ///< a homography needs at least 4
  double ransac_px = 4.0;            ///< RANSAC reprojection threshold
};

struct Verification {
  int training_features = 0;
  int matches = 0;              ///< ratio-test matches
  int required = 0;             ///< max(min_matches, ceil(fraction * training_features))
  int inliers = 0;              ///< RANSAC inliers of the homography
  bool recognized = false;      ///< matches >= required and a homography was found
  bool has_homography = false;
  cv::Matx33d homography;       ///< training image -> scene, pixels
  /// The training image's corners (0,0), (w,0), (w,h), (0,h) mapped into the scene.
  std::array<cv::Point2d, 4> corners{};
};

/// Matches the object's stored SIFT features with the scene's (within roi when non-empty).
Verification verifySift(const LearnedObject& object, const cv::Mat& scene, cv::Rect roi = cv::Rect(),
                        const VerificationParams& params = {});

/// Pinhole intrinsics, pixels.
struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
};

/// Pose of the object's planar face in the camera frame (x right, y down, z forward). The
/// face frame has its origin at the training box centre, x along training-image columns, y
/// along rows, z into the face.
struct PlanarPose {
  Eigen::Matrix3d R_camera_face = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_camera_face_m = Eigen::Vector3d::Zero();
};

/// Decomposes H (training pixels -> scene pixels) into the face pose: K^-1 H A = s [r1 r2 t],
/// where A maps face metres to training pixels (metres_per_pixel, box centre). r3 = r1 x r2,
/// R projected onto SO(3) by SVD; the sign is chosen so the face lies in front (t_z > 0).
/// Throws Error when metres_per_pixel <= 0 or H is degenerate.
PlanarPose poseFromHomography(const cv::Matx33d& H, const CameraIntrinsics& K,
                              double metres_per_pixel, cv::Point2d face_origin_px);

}  // namespace apprentice::vision
