// What the teleoperation window draws over the scene camera's image: the intended path (and
// the followed one where it differs), the tool's trail, the tool with a line down to its
// shadow point on the table, the hand's target, the virtual fixture's active line through the
// tool, and a status panel below the image. Points are projected with the host's calibration
// of the camera (intrinsics, distortion and its pose in the base frame); the tool comes from
// the firmware's telemetry.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "host/vision/camera_calibration.h"

namespace apprentice::teleop {

/// The marker colours (BGR). The tool is a filled disc of kToolColour, a colour the
/// rendered scene does not contain, so a screenshot can find it.
inline const cv::Scalar kToolColour{255, 0, 255};      ///< magenta
inline const cv::Scalar kTargetColour{255, 255, 0};    ///< cyan ring: where the hand asks the tool to be
inline const cv::Scalar kTrailColour{0, 255, 255};     ///< yellow: the tool's trail
inline const cv::Scalar kIntendedColour{0, 200, 0};    ///< green: the scenario's intended path
inline const cv::Scalar kFollowedColour{0, 140, 255};  ///< orange: the followed path where it differs
inline const cv::Scalar kFixtureColour{0, 0, 255};     ///< red: the fixture's active line
constexpr int kToolRadiusPx = 7;
constexpr int kStatusPanelPx = 44;  ///< height of the status panel under the image

/// The image pixels of base-frame points; nullopt for a point on or behind the camera's
/// image plane. Throws apprentice::Error when the camera is not located.
std::vector<std::optional<cv::Point2d>> projectToImage(const vision::CalibratedCamera& camera,
                                                       const std::vector<Eigen::Vector3d>& points_m);

/// What one view shows (base frame, metres).
struct ViewContent {
  std::optional<Eigen::Vector3d> tool_m;              ///< the tool from telemetry; none yet: not drawn
  std::optional<Eigen::Vector3d> target_m;            ///< the hand's target for the tool
  std::vector<Eigen::Vector3d> trail_m;               ///< the tool's trail, oldest first
  std::vector<Eigen::Vector3d> intended_m;            ///< the scenario's intended path
  std::vector<Eigen::Vector3d> followed_m;            ///< the followed path; drawn when it differs
  std::optional<Eigen::Vector3d> fixture_direction;   ///< unit direction of the active line state
  std::vector<std::string> status;                    ///< up to two lines for the panel
};

/// The frame (8-bit BGR, the calibration's image size) with the content drawn over it and the
/// status panel added below: kStatusPanelPx rows more than the frame. Throws
/// apprentice::Error for an empty or non-BGR frame or a camera that is not located.
cv::Mat drawTeleopView(const cv::Mat& frame, const vision::CalibratedCamera& camera, const ViewContent& content);

}  // namespace apprentice::teleop
