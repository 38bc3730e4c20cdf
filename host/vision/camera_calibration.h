// Calibrating a camera that looks at the robot's table: its intrinsics from chessboard views,
// its pose in the robot base frame from a chessboard lying on the table, the file it is kept
// in, and the two mappings perception needs (pixel to table point, point to pixel).
//
// Frames. Camera: x right, y down, z forward along the optical axis. Base: the robot base,
// z up; the table top is the plane z = 0 in the default scene. Board: see chessboard.h.
// A transform named a_from_b maps coordinates in b to coordinates in a.
// Pixels: the centre of the top-left pixel is (0, 0), as in OpenCV.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "host/vision/chessboard.h"
#include "proto/vision.pb.h"

namespace apprentice::vision {

/// What is known about one camera: pinhole intrinsics with OpenCV's distortion model, how
/// well they fitted, and where the camera is. Kept in files as the CameraCalibration message
/// of proto/vision.proto (saveCalibration, loadCalibration).
struct CalibratedCamera {
  std::string name;              ///< free text, e.g. "table-left"
  int width_px = 0;              ///< image size the intrinsics belong to
  int height_px = 0;
  double fx_px = 0, fy_px = 0;   ///< focal lengths, pixels
  double cx_px = 0, cy_px = 0;   ///< principal point, pixels
  /// Distortion in OpenCV's order: radial k1, k2, k3 and tangential p1, p2.
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  double rms_reprojection_px = 0;  ///< of the intrinsic calibration; 0 = not measured
  int views = 0;                   ///< images the intrinsics came from; 0 = not measured
  /// The camera in the robot base frame; unset until located (locateCamera).
  std::optional<Eigen::Isometry3d> base_from_camera;
  /// For a camera on the arm's last link: the camera in the flange frame (calibrateHandEye).
  std::optional<Eigen::Isometry3d> flange_from_camera;

  /// The 3x3 camera matrix [fx 0 cx; 0 fy cy; 0 0 1].
  cv::Matx33d cameraMatrix() const;
  /// (k1, k2, p1, p2, k3), as OpenCV takes them.
  cv::Vec<double, 5> distortion() const;
};

/// Throws Error, prefixed by `where` (a path, or what the calibration is), naming the first
/// field at fault as the file names it: an image size outside 1..65535, a focal length that
/// is not positive, a principal point outside the image (0..width, 0..height), a number that
/// is not finite, a negative RMS or view count, a pose whose rotation is not a rotation.
void checkCalibration(const CalibratedCamera& c, const std::string& where);

/// Choices of calibrateIntrinsics.
struct IntrinsicsOptions {
  /// The calibration is refused when its RMS reprojection error is above this, pixels.
  double max_rms_px = 1.0;
  /// Estimate the sixth-order radial term k3 as well (wide-angle lenses); otherwise k3 = 0,
  /// which is steadier for ordinary lenses and few views.
  bool estimate_k3 = false;
  /// The calibration is refused when no two views show the board turned by at least this
  /// much against each other (angle between the board normals): boards in parallel planes,
  /// such as all face-on, leave the focal length undetermined.
  double min_tilt_spread_deg = 15.0;
  /// The calibration is refused when OpenCV's standard deviation of fx or fy exceeds this
  /// fraction of it: the views do not pin the focal length down.
  double max_focal_std_ratio = 0.02;
};

/// Intrinsics from views of a chessboard held at different distances, tilts and places in
/// the image: findChessboard in each image, then cv::calibrateCamera over the views in which
/// the board was found. Images must all have the same size. Returns the intrinsics, the RMS
/// reprojection error and the number of views used; no pose. Throws Error when the board is
/// found in fewer than 3 images (saying in how many of how many), when the images differ in
/// size, when the fit fails or is not finite, when its RMS is above options.max_rms_px
/// (naming the worst view), or when the views leave the focal length undetermined
/// (min_tilt_spread_deg, max_focal_std_ratio).
CalibratedCamera calibrateIntrinsics(const std::vector<cv::Mat>& images, const ChessboardSpec& spec,
                                     const IntrinsicsOptions& options = {});

/// Choices of locateBoard and locateCamera.
struct LocateOptions {
  /// The pose is refused when the board's corners reproject worse than this, pixels: the
  /// intrinsics do not belong to this camera, or the board is bent. (One board's pose
  /// absorbs moderate intrinsic errors, so this catches gross ones only.)
  double max_rms_px = 1.0;
};

/// camera_from_board from the board's corners as findChessboard returns them: cv::solvePnP
/// (IPPE, then Levenberg-Marquardt) with the intrinsics and distortion of `calibration`.
/// Throws Error on a corner count that is not the board's, or when the corners do not fit
/// (options.max_rms_px).
Eigen::Isometry3d boardPoseFromCorners(const CalibratedCamera& calibration, const std::vector<cv::Point2f>& corners,
                                       const ChessboardSpec& spec, const LocateOptions& options = {});

/// Where the board is seen from the camera, camera_from_board: cv::solvePnP on the corners
/// findChessboard finds (boardPoseFromCorners). Throws Error when the image is not of the
/// calibration's size, the board is not found, or the corners do not fit.
Eigen::Isometry3d locateBoard(const CalibratedCamera& calibration, const cv::Mat& image, const ChessboardSpec& spec,
                              const LocateOptions& options = {});

/// The camera's pose in the base frame from one image of a chessboard lying at a known pose:
/// base_from_camera = base_from_board * inverse(camera_from_board). For a board lying printed
/// side up on the table at a marked spot, base_from_board is the spot's origin corner and its
/// heading about z (z = board thickness above the table top). Returns `calibration` with
/// base_from_camera set. Throws what locateBoard throws, and Error on a base_from_board
/// whose rotation is not a rotation.
CalibratedCamera locateCamera(const CalibratedCamera& calibration, const cv::Mat& image, const ChessboardSpec& spec,
                              const Eigen::Isometry3d& base_from_board, const LocateOptions& options = {});

/// The base-frame point where the ray through `pixel` (distortion removed) meets the
/// horizontal plane z = plane_z_m; nullopt when the ray is parallel to the plane or meets it
/// behind the camera. Throws Error when the calibration has no base_from_camera or the pixel
/// is not finite.
std::optional<Eigen::Vector3d> pixelToPlane(const CalibratedCamera& calibration, cv::Point2d pixel,
                                            double plane_z_m);

/// The pixel (distortion applied) at which the camera sees a base-frame point; nullopt when
/// the point is not in front of the camera. The pixel may lie outside the image. Throws Error
/// when the calibration has no base_from_camera.
std::optional<cv::Point2d> projectToPixel(const CalibratedCamera& calibration, const Eigen::Vector3d& base_point_m);

/// The calibration of a camera on the flange with the arm at base_from_flange:
/// base_from_camera = base_from_flange * flange_from_camera. Throws Error when the calibration
/// has no flange_from_camera.
CalibratedCamera cameraAtFlangePose(const CalibratedCamera& calibration, const Eigen::Isometry3d& base_from_flange);

/// The file message of a calibration and back. fromProto checks every field: the image size,
/// focal lengths and principal point must be present (distortion, RMS and view count may be
/// left out as 0), a pose present must have all its fields and a quaternion within 1e-3 of
/// unit length (it is then normalized), and whatever checkCalibration refuses. Its errors
/// begin with `where` and name the field as the file does ("intrinsics.fx_px",
/// "base_from_camera.qw").
CameraCalibration toProto(const CalibratedCamera& c);
CalibratedCamera fromProto(const CameraCalibration& m, const std::string& where);

/// Writes the calibration as protobuf JSON, atomically (a temporary file beside `path`,
/// then rename); an invalid calibration is refused before anything is written.
void saveCalibration(const std::string& path, const CalibratedCamera& c);
/// Reads and checks a file saveCalibration wrote (or a person did); errors name the path and
/// the field.
CalibratedCamera loadCalibration(const std::string& path);

}  // namespace apprentice::vision
