#include "host/robot/camera_setup.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "host/robot/pick_place.h"
#include "host/robot/sim_camera.h"

namespace apprentice::robot {
namespace {

void setPose(sim::Pose3& p, const Eigen::Isometry3d& X) { p = toPose3(X); }

sim::CalibrationTarget targetOf(const vision::ChessboardSpec& board) {
  sim::CalibrationTarget t;
  t.set_squares_x(uint32_t(board.cols + 1));
  t.set_squares_y(uint32_t(board.rows + 1));
  t.set_square_m(board.square_m);
  return t;
}

/// The target's pose (its printed face's centre) for a board frame pose: the origin corner
/// lies (cols - 1) / 2 and (rows - 1) / 2 squares from the centre.
Eigen::Isometry3d targetFromBoardPose(const vision::ChessboardSpec& b, const Eigen::Isometry3d& X_board) {
  return X_board * Eigen::Translation3d((b.cols - 1) * b.square_m / 2, (b.rows - 1) * b.square_m / 2, 0);
}

void show(link::SimClient& sim, const sim::CalibrationTarget& t) {
  sim::SimRequest req;
  *req.mutable_show_target() = t;
  sim.request(req);
}

/// The k-th of n board poses held up in front of a camera, in its frame: spread over the
/// image, tilted up to 26 degrees about both axes and rolled, at `distance_m`.
Eigen::Isometry3d heldPose(int k, int n, double distance_m) {
  const double a = 2 * M_PI * k / n;
  const double tilt_x = 0.45 * std::sin(a), tilt_y = 0.45 * std::cos(a * 1.5 + 0.4), roll = 0.25 * std::sin(3 * a);
  const double spread = 0.12 * distance_m;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(spread * std::cos(a), 0.8 * spread * std::sin(2 * a), distance_m);
  // Facing the camera (the print's z towards it, its y up in the image), then tilted.
  X.linear() = (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(tilt_y, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  return X;
}

/// Whether the board's white plate is the largest bright region of the image and lies clear
/// of the image border: what a person checks in the live image before keeping a view.
bool plateInView(const cv::Mat& bgr) {
  cv::Mat gray, bright, labels, stats, centroids;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  cv::threshold(gray, bright, 215, 255, cv::THRESH_BINARY);
  const int n = cv::connectedComponentsWithStats(bright, labels, stats, centroids);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (best == 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  if (best == 0 || size_t(stats.at<int>(best, cv::CC_STAT_AREA)) < bgr.total() / 50) return false;
  const int x = stats.at<int>(best, cv::CC_STAT_LEFT), y = stats.at<int>(best, cv::CC_STAT_TOP);
  const int w = stats.at<int>(best, cv::CC_STAT_WIDTH), h = stats.at<int>(best, cv::CC_STAT_HEIGHT);
  return x > 2 && y > 2 && x + w < bgr.cols - 2 && y + h < bgr.rows - 2;
}

}  // namespace

Joints cameraClearJoints() { return {M_PI, -1.571, 1.571, -1.571, -1.571, 0.0}; }

sim::Scene withArmOutOfView(sim::Scene scene) {
  if (scene.initial_joints_rad_size() == 0)
    for (double q : cameraClearJoints()) scene.add_initial_joints_rad(q);
  return scene;
}

sim::Scene withoutObjects(sim::Scene scene) {
  scene.clear_objects();
  return scene;
}

vision::CalibratedCamera calibrateOnClearedTable(link::SimClient& sim, const sim::Scene& scene,
                                                 const CameraSetupOptions& options) {
  sim.loadScene(withoutObjects(withArmOutOfView(scene)));
  return calibrateSimulatedCamera(sim, "scene", options).camera;
}

CameraSetupResult calibrateSimulatedCamera(link::SimClient& sim, const std::string& camera_name,
                                           const CameraSetupOptions& o) {
  vision::checkChessboardSpec(o.board);
  if (o.views < 3 || o.views > 60) throw Error("camera calibration: 3 to 60 views");
  SimCamera camera(sim, camera_name);
  CameraSetupResult result;
  std::vector<cv::Mat> images;
  sim::CalibrationTarget target = targetOf(o.board);
  target.set_camera(camera_name);
  // Like a person watching the live image: hold the board close, step back until all of it
  // is in the picture (its white plate clear of the image border), then keep the frame if the
  // chessboard is found in it.
  for (int k = 0; k < o.views; ++k) {
    for (double d = 0.4; d < 1.25; d += 0.1) {
      setPose(*target.mutable_pose(), targetFromBoardPose(o.board, heldPose(k, o.views, d)));
      show(sim, target);
      cv::Mat frame;
      camera.grab(frame);
      if (!plateInView(frame)) continue;
      if (vision::findChessboard(frame, o.board)) images.push_back(frame);
      break;
    }
    ++result.views_shown;
  }
  result.views_found = int(images.size());
  show(sim, sim::CalibrationTarget{});
  try {
    result.camera = vision::calibrateIntrinsics(images, o.board, o.intrinsics);
  } catch (const Error& e) {
    throw Error("camera '" + camera_name + "': " + e.what());
  }
  result.camera.name = camera_name;
  if (camera_name == "wrist") return result;

  Eigen::Isometry3d base_from_board = Eigen::Isometry3d::Identity();
  constexpr double kPlate_m = 0.002;  // the target's thickness: its print lies this high
  base_from_board.translation() = Eigen::Vector3d(o.board_x_m, o.board_y_m, kPlate_m);
  base_from_board.linear() = Eigen::AngleAxisd(o.board_theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sim::CalibrationTarget flat = targetOf(o.board);
  setPose(*flat.mutable_pose(), targetFromBoardPose(o.board, base_from_board));
  show(sim, flat);
  cv::Mat frame;
  camera.grab(frame);
  show(sim, sim::CalibrationTarget{});
  try {
    result.camera = vision::locateCamera(result.camera, frame, o.board, base_from_board);
  } catch (const Error& e) {
    throw Error("camera '" + camera_name + "': the board on the table at (" + std::to_string(o.board_x_m) + ", " +
                std::to_string(o.board_y_m) + "): " + e.what());
  }
  return result;
}

CalibrationError compareWithTruth(const vision::CalibratedCamera& c, const sim::CameraSpec& t) {
  CalibrationError e;
  e.fx_ratio = std::abs(c.fx_px - t.fx()) / t.fx();
  e.fy_ratio = std::abs(c.fy_px - t.fy()) / t.fy();
  e.principal_point_px = std::hypot(c.cx_px - t.cx(), c.cy_px - t.cy());
  if (c.base_from_camera) {
    const Eigen::Vector3d p(t.pose().position_m().x(), t.pose().position_m().y(), t.pose().position_m().z());
    const Eigen::Quaterniond q(t.pose().qw(), t.pose().qx(), t.pose().qy(), t.pose().qz());
    e.position_m = (c.base_from_camera->translation() - p).norm();
    e.rotation_deg = Eigen::AngleAxisd(q.toRotationMatrix().transpose() * c.base_from_camera->linear()).angle() * 180 / M_PI;
  }
  return e;
}

}  // namespace apprentice::robot
