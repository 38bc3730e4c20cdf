#include "host/vision/hand_eye_calibration.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace apprentice::vision {
namespace {

void checkFlangePose(const Eigen::Isometry3d& t, size_t i) {
  const std::string what = "hand-eye calibration: base_from_flange[" + std::to_string(i) + "]";
  if (!t.matrix().allFinite()) throw Error(what + " has a number that is not finite");
  const Eigen::Matrix3d R = t.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    throw Error(what + " has a rotation part that is not a rotation (not orthonormal, or a mirror)");
}

cv::Mat toCv(const Eigen::Matrix3d& R) {
  cv::Mat m(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.at<double>(r, c) = R(r, c);
  return m;
}

cv::Mat toCv(const Eigen::Vector3d& t) { return (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z()); }

// AX = XB has a unique X only when the flange turns about two or more non-parallel axes
// between the views; a turn about one axis leaves the camera's offset along it unknown.
bool rotationsSpanTwoAxes(const std::vector<Eigen::Matrix3d>& R) {
  std::vector<Eigen::Vector3d> axes;
  const double min_angle = 5.0 * M_PI / 180, min_axis_angle = 15.0 * M_PI / 180;
  for (size_t i = 0; i < R.size(); ++i)
    for (size_t j = i + 1; j < R.size(); ++j) {
      const Eigen::AngleAxisd a(R[i].transpose() * R[j]);
      if (a.angle() >= min_angle) axes.push_back(a.axis());
    }
  for (size_t i = 0; i < axes.size(); ++i)
    for (size_t j = i + 1; j < axes.size(); ++j)
      if (axes[i].cross(axes[j]).norm() >= std::sin(min_axis_angle)) return true;
  return false;
}

}  // namespace

HandEyeCalibration calibrateHandEye(const CalibratedCamera& calibration, const std::vector<cv::Mat>& images,
                                    const std::vector<Eigen::Isometry3d>& base_from_flange,
                                    const ChessboardSpec& spec, const HandEyeOptions& opt) {
  if (images.size() != base_from_flange.size())
    throw Error("hand-eye calibration: " + std::to_string(images.size()) + " images but " +
                std::to_string(base_from_flange.size()) + " flange poses; one pose per image is needed");
  for (size_t i = 0; i < base_from_flange.size(); ++i) checkFlangePose(base_from_flange[i], i);
  checkChessboardSpec(spec);
  checkCalibration(calibration, "hand-eye calibration: camera");

  std::vector<Eigen::Isometry3d> flange, board;  // base_from_flange and camera_from_board per view
  for (size_t i = 0; i < images.size(); ++i) {
    if (images[i].cols != calibration.width_px || images[i].rows != calibration.height_px)
      throw Error("hand-eye calibration: image " + std::to_string(i) + " is " + std::to_string(images[i].cols) +
                  "x" + std::to_string(images[i].rows) + " px but the calibration is for " +
                  std::to_string(calibration.width_px) + "x" + std::to_string(calibration.height_px));
    const auto corners = findChessboard(images[i], spec);
    if (!corners) continue;
    board.push_back(boardPoseFromCorners(calibration, *corners, spec, opt.locate));
    flange.push_back(base_from_flange[i]);
  }
  if (board.size() < 3)
    throw Error("hand-eye calibration: the " + std::to_string(spec.cols) + " x " + std::to_string(spec.rows) +
                " chessboard was found in " + std::to_string(board.size()) + " of " + std::to_string(images.size()) +
                " images; at least 3 views are needed");
  std::vector<Eigen::Matrix3d> flange_rotations;
  for (const auto& f : flange) flange_rotations.push_back(f.linear());
  if (!rotationsSpanTwoAxes(flange_rotations))
    throw Error("hand-eye calibration: the flange must turn about at least two different axes between the views "
                "(rotations of 5° or more, axes 15° or more apart); the given poses do not");

  std::vector<cv::Mat> R_gripper2base, t_gripper2base, R_target2cam, t_target2cam;
  for (size_t v = 0; v < board.size(); ++v) {
    R_gripper2base.push_back(toCv(Eigen::Matrix3d(flange[v].linear())));
    t_gripper2base.push_back(toCv(Eigen::Vector3d(flange[v].translation())));
    R_target2cam.push_back(toCv(Eigen::Matrix3d(board[v].linear())));
    t_target2cam.push_back(toCv(Eigen::Vector3d(board[v].translation())));
  }
  cv::Mat R_cam2gripper, t_cam2gripper;
  try {
    cv::calibrateHandEye(R_gripper2base, t_gripper2base, R_target2cam, t_target2cam, R_cam2gripper, t_cam2gripper,
                         opt.method);
  } catch (const cv::Exception& e) {
    throw Error("hand-eye calibration failed: " + std::string(e.err));
  }
  if (R_cam2gripper.empty() || !cv::checkRange(R_cam2gripper) || !cv::checkRange(t_cam2gripper))
    throw Error("hand-eye calibration failed: the result is not finite");

  HandEyeCalibration out;
  out.views = int(board.size());
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = R_cam2gripper.at<double>(r, c);
    out.flange_from_camera.translation()(r) = t_cam2gripper.at<double>(r);
  }
  // The solvers' rotation is orthonormal only to their working precision; make it exact.
  out.flange_from_camera.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();

  // Each view's idea of where the board is; their mean, and how far they scatter about it.
  std::vector<Eigen::Isometry3d> base_from_board;
  Eigen::Vector3d mean_position = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion_sum = Eigen::Vector4d::Zero();
  for (size_t v = 0; v < board.size(); ++v) {
    base_from_board.push_back(flange[v] * out.flange_from_camera * board[v]);
    mean_position += base_from_board.back().translation();
    Eigen::Quaterniond q(base_from_board.back().linear());
    if (quaternion_sum.dot(q.coeffs()) < 0) q.coeffs() = -q.coeffs();  // the same hemisphere as the sum
    quaternion_sum += q.coeffs();
  }
  mean_position /= double(board.size());
  Eigen::Quaterniond mean_rotation;
  mean_rotation.coeffs() = quaternion_sum.normalized();
  out.base_from_board = Eigen::Isometry3d::Identity();
  out.base_from_board.linear() = mean_rotation.toRotationMatrix();
  out.base_from_board.translation() = mean_position;
  double sum_p = 0, sum_r = 0;
  for (const auto& b : base_from_board) {
    sum_p += (b.translation() - mean_position).squaredNorm();
    const double angle = Eigen::AngleAxisd(mean_rotation.toRotationMatrix().transpose() * b.linear()).angle();
    sum_r += angle * angle;
  }
  out.position_spread_m = std::sqrt(sum_p / double(board.size()));
  out.rotation_spread_rad = std::sqrt(sum_r / double(board.size()));
  return out;
}

}  // namespace apprentice::vision
