// Camera subcommands: snap (one frame to a file), calibrate (a chessboard's views). The simulated robot's cameras are read over
// its sim endpoint; --source reads a real camera or a video through OpenCV instead.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "common/error.h"
#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "host/cli/robot_connection.h"
#include "host/robot/arm_kinematics.h"
#include "host/robot/camera_setup.h"
#include "host/robot/demo.h"
#include "host/robot/sim_camera.h"
#include "host/vision/camera.h"
#include "host/vision/camera_calibration.h"
#include "host/vision/image_io.h"
#include "proto/robot_report.pb.h"

namespace apprentice::cli {
namespace {

void addSnap(CLI::App* camera) {
  auto* c = camera->add_subcommand("snap", "take one frame from a camera and write it to an image file");
  auto con = std::make_shared<Connection>();
  auto out = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>("scene");
  auto source = std::make_shared<std::string>();
  con->addOptions(c);
  c->add_option("--out", *out, "image file to write (.png, .jpg, ...)")->required();
  auto* cam = c->add_option("--camera", *name, "the simulated robot's camera: scene | wrist")->capture_default_str();
  auto* src = c->add_option("--source", *source,
                            "read a real camera or a video through OpenCV instead: a device index (0), a "
                            "video file or an image pattern");
  src->excludes(cam);
  c->callback([=] {
    robot::SnapReport r;
    cv::Mat frame;
    if (!source->empty()) {
      vision::OpenCvCamera device(*source);
      if (!device.grab(frame)) throw Error("camera " + *source + ": no frame (end of the stream)");
      r.set_camera(*source);
    } else {
      con->startSimulatorIfNeeded();
      link::SimClient sim = con->sim("the simulator's cameras");
      if (con->process && con->scene_path.empty()) sim.loadScene(robot::demoScene());
      robot::SimCamera camera(sim, *name);
      camera.grab(frame);
      r.set_camera(*name);
      r.set_time_s(camera.lastTime_us() * 1e-6);
    }
    vision::writeImage(*out, frame);
    r.set_out(*out);
    r.set_width(uint32_t(frame.cols));
    r.set_height(uint32_t(frame.rows));
    printReport(r, con->json,
                "wrote " + *out + " (" + std::to_string(frame.cols) + " x " + std::to_string(frame.rows) + ", " +
                    r.camera() + ")");
  });
}

vision::ChessboardSpec parseBoard(const std::string& text, double square_m) {
  vision::ChessboardSpec b;
  char x = 0, tail = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &b.cols, &x, &b.rows, &tail) != 3 || (x != 'x' && x != 'X'))
    throw Error("--board: expected COLSxROWS inner corners, such as 9x6, got '" + text + "'");
  b.square_m = square_m;
  vision::checkChessboardSpec(b);
  return b;
}

std::vector<cv::Mat> folderImages(const std::string& dir) {
  vision::ImageFolderCamera folder(dir);
  std::vector<cv::Mat> images;
  for (const std::string& f : folder.files()) images.push_back(vision::readImage(f));
  return images;
}

void addCalibrate(CLI::App* camera) {
  auto* c = camera->add_subcommand(
      "calibrate",
      "calibrate a camera with a chessboard: intrinsics from views of it held up, the scene camera's pose in the "
      "base frame from it lying on the table at --board-at, the wrist camera's pose on the flange from the arm "
      "looking at it there (hand-eye calibration); the simulated robot's cameras, or images of a real one");
  auto con = std::make_shared<Connection>();
  auto out = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>("scene");
  auto board = std::make_shared<std::string>("9x6");
  auto square = std::make_shared<double>(0.025);
  auto views = std::make_shared<int>(12);
  auto hand_eye_views = std::make_shared<int>(14);
  auto at = std::make_shared<std::string>("-0.60,-0.15,0");
  auto images = std::make_shared<std::string>();
  auto table_image = std::make_shared<std::string>();
  con->addOptions(c);
  c->add_option("--out", *out, "calibration file to write (JSON CameraCalibration)")->required();
  auto* cam = c->add_option("--camera", *name, "the simulated robot's camera: scene | wrist")->capture_default_str();
  c->add_option("--board", *board, "inner corners COLSxROWS (one odd, one even)")->capture_default_str();
  c->add_option("--square-m", *square, "side of one square (m)")->capture_default_str();
  c->add_option("--views", *views, "board poses for the intrinsics (simulated camera)")->capture_default_str();
  c->add_option("--board-at", *at,
                "x,y,theta_deg of the board's origin corner lying on the table (base frame): the known spot the "
                "scene camera is located from; where the wrist camera looks at it for hand-eye calibration")
      ->capture_default_str();
  c->add_option("--hand-eye-views", *hand_eye_views,
                "wrist camera: flange poses the arm looks at the lying board from (4 to 40)")
      ->capture_default_str();
  auto* img = c->add_option("--images", *images, "a folder of images of the board held up (a real camera)");
  c->add_option("--table-image", *table_image, "an image of the board lying at --board-at (with --images)");
  img->excludes(cam);
  c->callback([=] {
    const vision::ChessboardSpec spec = parseBoard(*board, *square);
    const std::vector<double> a = parseList(*at, "--board-at", 3, 3);
    robot::CalibrationReport r;
    vision::CalibratedCamera cal;
    if (!images->empty()) {
      cal = vision::calibrateIntrinsics(folderImages(*images), spec);
      cal.name = *images;
      r.set_views_found(uint32_t(cal.views));
      if (!table_image->empty()) {
        Eigen::Isometry3d base_from_board = Eigen::Isometry3d::Identity();
        base_from_board.translation() = Eigen::Vector3d(a[0], a[1], 0.0);
        base_from_board.linear() = Eigen::AngleAxisd(a[2] * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        cal = vision::locateCamera(cal, vision::readImage(*table_image), spec, base_from_board);
      }
      r.set_camera(*images);
    } else {
      if (!table_image->empty()) throw Error("--table-image goes with --images (a real camera's pictures)");
      robot::CameraSetupOptions o;
      o.board = spec;
      o.views = *views;
      o.board_x_m = a[0];
      o.board_y_m = a[1];
      o.board_theta_rad = a[2] * M_PI / 180;
      o.hand_eye_views = *hand_eye_views;
      const bool wrist = *name == "wrist";
      if (wrist) robot::handEyeFlangePoses(Eigen::Vector3d(a[0], a[1], 0), o);  // the options, before a robot starts
      const bool own_robot = con->link_url.empty();
      con->startSimulatorIfNeeded();
      link::SimClient sim = con->sim("the simulator's cameras");
      robot::CameraSetupResult res;
      std::optional<Eigen::Isometry3d> flange_now;
      if (wrist) {
        // Intrinsics with the camera facing up, then its place on the flange: the arm looks at
        // the board lying on the table.
        link::LinkClient& l = con->open();
        res = robot::calibrateWristCamera(l, sim, o);
        r.set_hand_eye_poses(uint32_t(res.hand_eye_poses));
        r.set_hand_eye_views(uint32_t(res.hand_eye->views));
        r.set_hand_eye_position_spread_m(res.hand_eye->position_spread_m);
        r.set_hand_eye_rotation_spread_deg(res.hand_eye->rotation_spread_rad * 180 / M_PI);
        flange_now = robot::flangePose(robot::jointsOf(robot::waitStill(l)));
      } else {
        // The robot this started moves its arm out of the view first; a robot given by --link
        // is left as it is (park it out of view before calibrating).
        if (own_robot) robot::Robot(con->open()).moveJoints(robot::cameraClearJoints());
        res = robot::calibrateSimulatedCamera(sim, *name, o);
      }
      cal = res.camera;
      r.set_camera(*name);
      r.set_views_shown(uint32_t(res.views_shown));
      r.set_views_found(uint32_t(res.views_found));
      // Only to score the calibration, after it is made: the simulator's true camera (none
      // from a simulator that refuses ground truth: the calibration then stands unchecked).
      if (const auto truth = robot::trueCamera(sim, *name)) {
        const robot::CalibrationError e = robot::compareWithTruth(cal, *truth, flange_now);
        r.set_truth_known(true);
        r.set_truth_position_error_m(e.position_m);
        r.set_truth_rotation_error_deg(e.rotation_deg);
        r.set_truth_focal_error(std::max(e.fx_ratio, e.fy_ratio));
        r.set_truth_principal_point_error_px(e.principal_point_px);
        r.set_truth_flange_position_error_m(e.flange_position_m);
        r.set_truth_flange_rotation_error_deg(e.flange_rotation_deg);
      }
    }
    vision::saveCalibration(*out, cal);
    r.set_out(*out);
    r.set_rms_reprojection_px(cal.rms_reprojection_px);
    r.set_fx_px(cal.fx_px);
    r.set_fy_px(cal.fy_px);
    r.set_cx_px(cal.cx_px);
    r.set_cy_px(cal.cy_px);
    r.set_k1(cal.k1);
    r.set_k2(cal.k2);
    r.set_located(cal.base_from_camera.has_value());
    r.set_on_flange(cal.flange_from_camera.has_value());
    char text[512];
    std::snprintf(text, sizeof(text), "wrote %s: %s camera, %u views, RMS %.3f px, f = %.1f / %.1f px%s",
                  out->c_str(), r.camera().c_str(), r.views_found(), cal.rms_reprojection_px, cal.fx_px, cal.fy_px,
                  cal.base_from_camera ? ", located on the table" : "");
    std::string t = text;
    if (cal.flange_from_camera) {
      const Eigen::Vector3d p = cal.flange_from_camera->translation();
      std::snprintf(text, sizeof(text),
                    "\non the flange at (%.4f, %.4f, %.4f) m from %u of %u views (spread %.2f mm, %.3f deg)", p.x(),
                    p.y(), p.z(), r.hand_eye_views(), r.hand_eye_poses(), r.hand_eye_position_spread_m() * 1000,
                    r.hand_eye_rotation_spread_deg());
      t += text;
    }
    if (r.truth_known()) {
      if (cal.base_from_camera) {
        std::snprintf(text, sizeof(text), "\nagainst the true camera: %.2f mm, %.3f deg, focal %.2f %%, principal point %.2f px",
                      r.truth_position_error_m() * 1000, r.truth_rotation_error_deg(), r.truth_focal_error() * 100,
                      r.truth_principal_point_error_px());
      } else {
        std::snprintf(text, sizeof(text), "\nagainst the true camera: focal %.2f %%, principal point %.2f px",
                      r.truth_focal_error() * 100, r.truth_principal_point_error_px());
      }
      t += text;
      if (cal.flange_from_camera) {
        std::snprintf(text, sizeof(text), "\non the flange against the true camera: %.2f mm, %.3f deg",
                      r.truth_flange_position_error_m() * 1000, r.truth_flange_rotation_error_deg());
        t += text;
      }
    }
    printReport(r, con->json, t);
  });
}

static CommandRegistrar reg([](CLI::App& root) {
  auto* camera = subcommandGroup(root, "camera", "the robot's cameras: snap, calibrate");
  addSnap(camera);
  addCalibrate(camera);
});

}  // namespace
}  // namespace apprentice::cli
