// Hand-eye calibration of a camera riding on the arm's last link: where the camera sits on
// the flange, from views of a chessboard that stays put while the arm moves.
#pragma once
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "host/vision/camera_calibration.h"

namespace apprentice::vision {

/// Choices of calibrateHandEye.
struct HandEyeOptions {
  /// cv::calibrateHandEye's solver.
  cv::HandEyeCalibrationMethod method = cv::CALIB_HAND_EYE_PARK;
  LocateOptions locate;  ///< for the board pose in each view
};

/// What calibrateHandEye found.
struct HandEyeCalibration {
  Eigen::Isometry3d flange_from_camera = Eigen::Isometry3d::Identity();
  /// Where the board was, from the mean over the views of
  /// base_from_flange * flange_from_camera * camera_from_board.
  Eigen::Isometry3d base_from_board = Eigen::Isometry3d::Identity();
  int views = 0;                ///< views in which the board was found and used
  /// RMS over the views of how far each view's base_from_board lies from the mean: position
  /// (metres) and rotation angle (radians). Large values mean the flange poses and the images
  /// do not agree (wrong pairing, a board that moved, poor kinematics).
  double position_spread_m = 0;
  double rotation_spread_rad = 0;
};

/// flange_from_camera from images of a chessboard fixed in the workspace, each taken with the
/// arm at the matching base_from_flange (flange in the robot base frame, from the arm's
/// forward kinematics). Uses the camera's intrinsics from `calibration`. Views in which the
/// board is not found are left out. The arm should turn the camera about at least two
/// different axes between views, by tens of degrees: the solution is only as good as those
/// rotations. Throws Error when the image and pose counts differ, a pose is not rigid or not
/// finite, the board is found in fewer than 3 images, or no two rotations between views of
/// 5° or more have axes at least 15° apart.
HandEyeCalibration calibrateHandEye(const CalibratedCamera& calibration, const std::vector<cv::Mat>& images,
                                    const std::vector<Eigen::Isometry3d>& base_from_flange,
                                    const ChessboardSpec& spec, const HandEyeOptions& options = {});

}  // namespace apprentice::vision
