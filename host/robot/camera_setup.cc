#include "host/robot/camera_setup.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "host/robot/arm_kinematics.h"
#include "host/robot/demo.h"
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

/// Whether the largest region brighter than `level` is big (a fiftieth of the image) and lies
/// clear of the image border.
bool largestBrightRegionClear(const cv::Mat& gray, double level) {
  cv::Mat bright, labels, stats, centroids;
  cv::threshold(gray, bright, level, 255, cv::THRESH_BINARY);
  const int n = cv::connectedComponentsWithStats(bright, labels, stats, centroids);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (best == 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  if (best == 0 || size_t(stats.at<int>(best, cv::CC_STAT_AREA)) < gray.total() / 50) return false;
  const int x = stats.at<int>(best, cv::CC_STAT_LEFT), y = stats.at<int>(best, cv::CC_STAT_TOP);
  const int w = stats.at<int>(best, cv::CC_STAT_WIDTH), h = stats.at<int>(best, cv::CC_STAT_HEIGHT);
  return x > 2 && y > 2 && x + w < gray.cols - 2 && y + h < gray.rows - 2;
}

/// Whether the board's white plate is the largest bright region of the image and lies clear
/// of the image border: what a person checks in the live image before keeping a view. A plate
/// turned away from the ceiling's light (held up before a camera that looks up) is grey, not
/// white: then the brightest there is counts as bright.
bool plateInView(const cv::Mat& bgr) {
  cv::Mat gray, smooth;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  if (largestBrightRegionClear(gray, 215)) return true;
  cv::GaussianBlur(gray, smooth, cv::Size(5, 5), 0);
  double lo = 0, hi = 0;
  cv::minMaxLoc(smooth, &lo, &hi);
  return hi < 215 && largestBrightRegionClear(gray, 0.88 * hi);
}

/// The board lying flat on the table: its origin corner at (x, y), turned by theta about z,
/// its print 2 mm (the target's thickness) above the table top.
Eigen::Isometry3d lyingBoardPose(const CameraSetupOptions& o) {
  constexpr double kPlate_m = 0.002;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(o.board_x_m, o.board_y_m, kPlate_m);
  X.linear() = Eigen::AngleAxisd(o.board_theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

}  // namespace

Joints cameraClearJoints() { return {M_PI, -1.571, 1.571, -1.571, -1.571, 0.0}; }

Joints wristFacingUpJoints() { return {0.0, -1.571, 1.571, 1.571, -1.571, 0.0}; }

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

  const Eigen::Isometry3d base_from_board = lyingBoardPose(o);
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

std::vector<Eigen::Isometry3d> handEyeFlangePoses(const Eigen::Vector3d& centre, const CameraSetupOptions& o) {
  if (o.hand_eye_views < 4 || o.hand_eye_views > 40)
    throw Error("hand-eye calibration: 4 to 40 views (" + std::to_string(o.hand_eye_views) + " asked)");
  if (!(o.hand_eye_distance_m >= 0.2 && o.hand_eye_distance_m <= 0.8))
    throw Error("hand-eye calibration: the distance to the board must be 0.2 to 0.8 m");
  if (!(o.hand_eye_max_tilt_deg >= 10 && o.hand_eye_max_tilt_deg <= 45))
    throw Error("hand-eye calibration: the largest tilt must be 10 to 45 deg");
  if (!centre.allFinite()) throw Error("hand-eye calibration: the board's place must be finite");
  // The views turn from the tool pointing straight down with the jaws as at home.
  const Eigen::Matrix3d R_home = toolDown(flangePose(homeJoints()).linear().col(1));
  const double max_tilt = o.hand_eye_max_tilt_deg * M_PI / 180;
  std::vector<Eigen::Isometry3d> poses;
  const int n = o.hand_eye_views;
  for (int k = 0; k < n; ++k) {
    // Round the board in order (short moves between neighbours), alternately tilted far and
    // less far, and turned about the tool axis back and forth.
    const double tilt = k == 0 ? 0.0 : max_tilt * (k % 2 ? 1.0 : 0.6);
    const double azimuth = k == 0 ? 0.0 : 2 * M_PI * (k - 1) / (n - 1);
    const double roll = k == 0 ? 0.0 : (40.0 * M_PI / 180) * std::sin(2.4 * k + 0.5);
    const Eigen::Vector3d from_board(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
                                     std::cos(tilt));
    const Eigen::Matrix3d tilt_R =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, 0, 1), from_board).toRotationMatrix();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = tilt_R * R_home * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = centre + o.hand_eye_distance_m * from_board;
    poses.push_back(X);
  }
  return poses;
}

HandEyeSetupResult calibrateWristOnFlange(link::LinkClient& link, link::SimClient& sim,
                                          const vision::CalibratedCamera& intrinsics, const CameraSetupOptions& o) {
  vision::checkChessboardSpec(o.board);
  const Eigen::Isometry3d base_from_board = lyingBoardPose(o);
  const Eigen::Isometry3d target_pose = targetFromBoardPose(o.board, base_from_board);
  const std::vector<Eigen::Isometry3d> plan = handEyeFlangePoses(target_pose.translation(), o);
  Robot robot(link);
  SimCamera camera(sim, "wrist");
  HandEyeSetupResult result;
  std::vector<cv::Mat> images;
  std::vector<Eigen::Isometry3d> base_from_flange;
  sim::CalibrationTarget flat = targetOf(o.board);
  setPose(*flat.mutable_pose(), target_pose);
  show(sim, flat);
  robot.moveJoints(homeJoints());
  robot.openGripper();  // the open jaws stand at the sides of the wrist camera's view
  try {
    for (size_t k = 0; k < plan.size(); ++k) {
      try {
        robot.moveTool(tcpOfFlange(plan[k]));
      } catch (const Error& e) {
        throw Error("hand-eye view " + std::to_string(k + 1) + " of " + std::to_string(plan.size()) +
                    " looking at the board at (" + std::to_string(o.board_x_m) + ", " + std::to_string(o.board_y_m) +
                    "): " + e.what());
      }
      // The joints of a still arm and the frame taken then belong together.
      const link::Telemetry still = waitStill(link);
      base_from_flange.push_back(flangePose(jointsOf(still)));
      cv::Mat frame;
      camera.grab(frame);
      images.push_back(frame);
      ++result.poses;
    }
  } catch (...) {
    show(sim, sim::CalibrationTarget{});
    throw;
  }
  show(sim, sim::CalibrationTarget{});
  robot.moveTool(tcpOfFlange(plan.front()));
  robot.moveJoints(homeJoints());
  try {
    result.hand_eye = vision::calibrateHandEye(intrinsics, images, base_from_flange, o.board);
  } catch (const Error& e) {
    throw Error(std::string("camera 'wrist': ") + e.what());
  }
  result.camera = intrinsics;
  result.camera.flange_from_camera = result.hand_eye.flange_from_camera;
  return result;
}

CameraSetupResult calibrateWristCamera(link::LinkClient& link, link::SimClient& sim, const CameraSetupOptions& o) {
  handEyeFlangePoses(targetFromBoardPose(o.board, lyingBoardPose(o)).translation(), o);  // the options, first
  Robot(link).moveJoints(wristFacingUpJoints());
  CameraSetupResult r = calibrateSimulatedCamera(sim, "wrist", o);
  const HandEyeSetupResult he = calibrateWristOnFlange(link, sim, r.camera, o);
  r.camera = he.camera;
  r.hand_eye = he.hand_eye;
  r.hand_eye_poses = he.poses;
  return r;
}

std::optional<sim::CameraSpec> trueCamera(link::SimClient& sim, const std::string& name) {
  sim::SimRequest truth;
  truth.set_get_cameras(true);
  sim::SimResponse t;
  try {
    t = sim.request(truth);
  } catch (const Error&) {
    return std::nullopt;  // a simulator that refuses ground truth
  }
  for (const sim::CameraSpec& c : t.cameras())
    if (c.name() == name) return c;
  return std::nullopt;
}

CalibrationError compareWithTruth(const vision::CalibratedCamera& c, const sim::CameraSpec& t,
                                  const std::optional<Eigen::Isometry3d>& base_from_flange_now) {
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
  if (c.flange_from_camera && base_from_flange_now) {
    const Eigen::Isometry3d truth = base_from_flange_now->inverse() * toIsometry(t.pose());
    e.flange_position_m = (c.flange_from_camera->translation() - truth.translation()).norm();
    e.flange_rotation_deg =
        Eigen::AngleAxisd(truth.linear().transpose() * c.flange_from_camera->linear()).angle() * 180 / M_PI;
  }
  return e;
}

}  // namespace apprentice::robot
