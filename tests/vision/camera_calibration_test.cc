// Camera calibration against the simulator's pinhole renderer: a printed chessboard is a thin
// box whose top face carries the board texture, so the true intrinsics, the true board
// corners and the true camera pose are all known exactly.
#include "host/vision/camera_calibration.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/files.h"
#include "tests/common/expect_error.h"
#include "host/vision/chessboard.h"
#include "host/vision/hand_eye_calibration.h"
#include "sim/camera/pinhole_renderer.h"

namespace apprentice::vision {
namespace {

namespace simcam = apprentice::sim::camera;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
constexpr int kWidth = 640, kHeight = 480;
constexpr double kFocalPx = 520;
constexpr double kThicknessM = 0.002;  // the board is a 2 mm plate
const ChessboardSpec kSpec{9, 6, 0.025};

// ---- the rendered board --------------------------------------------------------------------

// The board printed as the top texture of a box, with a white margin of one square. The
// renderer maps the top texture's coordinates linearly onto the face: texture (0, 0) (the
// centre of the top-left texel, OpenCV's convention) at object (-x/2, +y/2), texture
// (cols, rows) at (+x/2, -y/2); texture up is object +y, so seen from above the print looks
// like the image. Board square (i, j) (chessboard.h) is black when i + j is even, j counting
// up from the bottom of the texture.
struct BoardPrint {
  cv::Mat texture;
  Eigen::Vector3d box_size_m;
  Eigen::Isometry3d object_from_board = Eigen::Isometry3d::Identity();
};

BoardPrint boardPrint(const ChessboardSpec& s) {
  const int sq = 20, margin = sq;  // texels per square; the texture stays smaller than its image
  const int w = (s.cols + 1) * sq + 2 * margin, h = (s.rows + 1) * sq + 2 * margin;
  BoardPrint b;
  b.texture = cv::Mat(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int j = 0; j <= s.rows; ++j)
    for (int i = 0; i <= s.cols; ++i)
      if ((i + j) % 2 == 0)
        b.texture(cv::Rect(margin + i * sq, h - margin - (j + 1) * sq, sq, sq)).setTo(cv::Scalar::all(0));
  const double m_per_texel = s.square_m / sq;
  b.box_size_m = {w * m_per_texel, h * m_per_texel, kThicknessM};
  // Corner (0, 0) is the texel edge at column margin + sq, row h - margin - sq (the renderer
  // maps texel edges 0 .. cols onto the face's edges).
  const double u = margin + sq, v = h - margin - sq;
  b.object_from_board.translation() = Eigen::Vector3d(-b.box_size_m.x() / 2 + u * m_per_texel,
                                                      b.box_size_m.y() / 2 - v * m_per_texel, kThicknessM / 2);
  return b;
}

const BoardPrint& board() {
  static const BoardPrint b = boardPrint(kSpec);
  return b;
}

simcam::PinholeCamera trueCamera(const Eigen::Isometry3d& base_from_camera) {
  simcam::PinholeCamera c;
  c.fx = c.fy = kFocalPx;
  c.cx = kWidth / 2.0;
  c.cy = kHeight / 2.0;
  c.width = kWidth;
  c.height = kHeight;
  c.world_from_camera = base_from_camera;
  return c;
}

// A camera `distance_m` from `target` (base frame), `elevation_deg` above the table plane
// (90 = looking straight down), from the direction `azimuth_deg` about base z, turned by
// `roll_deg` about its optical axis.
Eigen::Isometry3d cameraLookingAt(const Eigen::Vector3d& target, double azimuth_deg, double elevation_deg,
                                  double distance_m, double roll_deg) {
  const double az = azimuth_deg * kDeg, el = elevation_deg * kDeg;
  const Eigen::Vector3d eye =
      target + distance_m * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Isometry3d t =
      simcam::PinholeCamera::lookAt(eye, target, kFocalPx, kFocalPx, kWidth, kHeight).world_from_camera;
  return t * Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitZ());
}

Eigen::Isometry3d boardOnTable(double x_m, double y_m, double yaw_deg) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x_m, y_m, kThicknessM);
  t.linear() = Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

// The true pixels of the board's inner corners, in chessboardCorners' order.
std::vector<cv::Point2f> trueCorners(const simcam::PinholeCamera& cam, const Eigen::Isometry3d& base_from_board) {
  std::vector<cv::Point2f> out;
  for (const cv::Point3f& p : chessboardCorners(kSpec)) {
    const Eigen::Vector2d px = cam.project(base_from_board * Eigen::Vector3d(p.x, p.y, p.z));
    out.emplace_back(float(px.x()), float(px.y()));
  }
  return out;
}

// The image of the table with the board at base_from_board (or without a board), sensor
// noise and blur on.
cv::Mat render(const simcam::PinholeCamera& cam, const std::optional<Eigen::Isometry3d>& base_from_board,
               uint64_t seed) {
  simcam::RenderScene scene;
  if (base_from_board) {
    // The whole print must be in view, as a user would hold it.
    const BoardPrint& b = board();
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5}) {
        const Eigen::Vector3d corner = *base_from_board * b.object_from_board.inverse() *
                                       Eigen::Vector3d(sx * b.box_size_m.x(), sy * b.box_size_m.y(), 0);
        double z;
        const Eigen::Vector2d px = cam.project(corner, &z);
        EXPECT_TRUE(z > 0 && px.x() > 2 && px.y() > 2 && px.x() < cam.width - 3 && px.y() < cam.height - 3)
            << "test view does not show the whole board";
      }
    simcam::TexturedObject o;
    o.name = "chessboard";
    o.size_m = b.box_size_m;
    o.world_from_object = *base_from_board * b.object_from_board.inverse();
    o.front = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(230));  // the plate's edges
    o.top = b.texture;
    scene.objects.push_back(o);
  }
  simcam::RenderOptions opt;
  opt.noise_sigma = 2.0;
  opt.blur_sigma_px = 0.6;
  opt.seed = seed;
  return simcam::render(scene, cam, simcam::Lighting::ceilingFluorescent(), opt).bgr;
}

// Ten views of a board lying on the table, from all round it, 20-40° from straight above,
// at 0.55-0.75 m, rolled, the board centred or near a side or corner of the image (the
// distortion is only pinned down where boards were seen).
struct View {
  double azimuth_deg, elevation_deg, distance_m, roll_deg;
  double du_px, dv_px;  ///< where the board's centre appears, from the image centre
};
const View kViews[] = {
    {0, 55, 0.60, 0, 0, 0},           {40, 60, 0.70, 15, -150, -100}, {80, 50, 0.70, -20, 160, -100},
    {130, 62, 0.75, 10, -150, 100},   {180, 58, 0.75, -10, 150, 100}, {220, 52, 0.70, 25, 0, -120},
    {270, 62, 0.65, 0, 0, 120},       {310, 48, 0.70, -15, -160, 0},  {20, 70, 0.70, 30, 150, 0},
    {200, 65, 0.55, -25, 0, 0}};

// The board's centre for a board whose origin corner is at the base origin.
Eigen::Vector3d boardCentre() { return Eigen::Vector3d(4 * kSpec.square_m, 2.5 * kSpec.square_m, kThicknessM); }

std::vector<cv::Mat> intrinsicViews(size_t count) {
  std::vector<cv::Mat> images;
  for (size_t i = 0; i < count && i < std::size(kViews); ++i) {
    const View& v = kViews[i];
    // Turning the camera by atan(d / f) about its y (x) axis moves the board by d pixels.
    const Eigen::Isometry3d cam =
        cameraLookingAt(boardCentre(), v.azimuth_deg, v.elevation_deg, v.distance_m, v.roll_deg) *
        Eigen::AngleAxisd(-std::atan(v.du_px / kFocalPx), Eigen::Vector3d::UnitY()) *
        Eigen::AngleAxisd(std::atan(v.dv_px / kFocalPx), Eigen::Vector3d::UnitX());
    images.push_back(render(trueCamera(cam), boardOnTable(0, 0, 0), 100 + i));
  }
  return images;
}

CalibratedCamera trueCalibration() {
  CalibratedCamera c;
  c.name = "true";
  c.width_px = kWidth;
  c.height_px = kHeight;
  c.fx_px = c.fy_px = kFocalPx;
  c.cx_px = kWidth / 2.0;
  c.cy_px = kHeight / 2.0;
  return c;
}

double angleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() / kDeg;
}

using apprentice::test::expectErrorIn;

// Expects `f` to throw an Error whose message contains each of the needles; failures name
// the line of the call.
#define expectError(f, ...)         \
  do {                              \
    SCOPED_TRACE("expectError");    \
    expectErrorIn(f, __VA_ARGS__);  \
  } while (0)

// ---- the board frame -----------------------------------------------------------------------

TEST(vision_Chessboard, CornerZeroIsTheBoardOriginHoweverTheBoardIsTurned) {
  // The board turned every way on the table and seen from several sides: findChessboard's
  // corner k is always the board-frame corner k.
  const Eigen::Isometry3d cams[] = {cameraLookingAt({0.1, 0.06, 0}, -90, 60, 0.6, 0),
                                    cameraLookingAt({0.1, 0.06, 0}, 90, 55, 0.6, 10),
                                    cameraLookingAt({0.1, 0.06, 0}, 200, 65, 0.55, -30)};
  const double yaws[] = {0, 90, 180, 270, 33};
  uint64_t seed = 1;
  double worst_of_all = 0;
  for (const auto& pose : cams)
    for (double yaw : yaws) {
      // The board turned about its centre, which stays near (0.1, 0.06).
      const Eigen::Isometry3d spin = boardOnTable(0.1, 0.06, yaw);
      const Eigen::Isometry3d base_from_board = spin * Eigen::Translation3d(-boardCentre().x(), -boardCentre().y(), 0);
      const simcam::PinholeCamera cam = trueCamera(pose);
      const auto found = findChessboard(render(cam, base_from_board, seed++), kSpec);
      ASSERT_TRUE(found) << "yaw " << yaw;
      const auto truth = trueCorners(cam, base_from_board);
      double worst = 0;
      for (size_t k = 0; k < truth.size(); ++k) worst = std::max(worst, double(cv::norm((*found)[k] - truth[k])));
      EXPECT_LT(worst, 0.3) << "yaw " << yaw << ": a corner is " << worst << " px from where it should be";
      worst_of_all = std::max(worst_of_all, worst);
    }
  std::printf("board frame: worst corner %.3f px from its true pixel over %d views\n", worst_of_all, int(seed - 1));
}

TEST(vision_Chessboard, SpecsWithAnAmbiguousOriginAreRefused) {
  expectError([] { checkChessboardSpec({8, 6, 0.025}); }, {"8 x 6", "odd"});
  expectError([] { checkChessboardSpec({9, 7, 0.025}); }, {"odd"});
  expectError([] { checkChessboardSpec({2, 5, 0.025}); }, {"at least 3"});
  expectError([] { checkChessboardSpec({9, 6, -0.01}); }, {"square size"});
  expectError([] { checkChessboardSpec({9, 6, NAN}); }, {"square size"});
  const auto corners = chessboardCorners(kSpec);
  ASSERT_EQ(corners.size(), 54u);
  EXPECT_FLOAT_EQ(corners[1].x, 0.025f);
  EXPECT_FLOAT_EQ(corners[9].y, 0.025f);
  EXPECT_FLOAT_EQ(corners[53].x, 0.2f);
  EXPECT_FLOAT_EQ(corners[53].y, 0.125f);
}

TEST(vision_Chessboard, UnusableImagesAreRefused) {
  expectError([] { findChessboard(cv::Mat(), kSpec); }, {"empty"});
  expectError([] { findChessboard(cv::Mat(10, 10, CV_32F, cv::Scalar(0)), kSpec); }, {"8-bit"});
  expectError([] { findChessboard(cv::Mat(10, 10, CV_8UC2, cv::Scalar(0)), kSpec); }, {"2 channels"});
  EXPECT_FALSE(findChessboard(cv::Mat(48, 64, CV_8UC1, cv::Scalar(128)), kSpec));
}

// ---- intrinsics ----------------------------------------------------------------------------

TEST(vision_CameraCalibration, IntrinsicsFromTenViewsMatchTheTrueCamera) {
  const CalibratedCamera c = calibrateIntrinsics(intrinsicViews(10), kSpec);
  std::printf("intrinsics: fx %.3f fy %.3f cx %.3f cy %.3f k1 %.5f k2 %.5f p1 %.6f p2 %.6f rms %.4f px, %d views\n",
              c.fx_px, c.fy_px, c.cx_px, c.cy_px, c.k1, c.k2, c.p1, c.p2, c.rms_reprojection_px, c.views);
  EXPECT_EQ(c.width_px, kWidth);
  EXPECT_EQ(c.height_px, kHeight);
  EXPECT_EQ(c.views, 10);
  EXPECT_NEAR(c.fx_px, kFocalPx, 0.01 * kFocalPx);
  EXPECT_NEAR(c.fy_px, kFocalPx, 0.01 * kFocalPx);
  EXPECT_NEAR(c.cx_px, kWidth / 2.0, 3.0);
  EXPECT_NEAR(c.cy_px, kHeight / 2.0, 3.0);
  EXPECT_LT(c.rms_reprojection_px, 0.5);
  EXPECT_GT(c.rms_reprojection_px, 0.0);
  EXPECT_EQ(c.k3, 0.0);  // not estimated by default
  EXPECT_FALSE(c.base_from_camera);
  // The renderer has no lens distortion: the fitted one moves no pixel of the image by more
  // than half a pixel. Compare each image corner's pixel with and without it.
  CalibratedCamera located = c, undistorted = c;
  located.base_from_camera = undistorted.base_from_camera = Eigen::Isometry3d::Identity();
  undistorted.k1 = undistorted.k2 = undistorted.p1 = undistorted.p2 = undistorted.k3 = 0;
  for (double x : {0.0, double(kWidth - 1)})
    for (double y : {0.0, double(kHeight - 1)}) {
      const Eigen::Vector3d ray((x - c.cx_px) / c.fx_px, (y - c.cy_px) / c.fy_px, 1.0);
      const cv::Point2d with = *projectToPixel(located, ray), without = *projectToPixel(undistorted, ray);
      EXPECT_LT(cv::norm(with - without), 0.5) << "at image corner (" << x << ", " << y << ")";
    }
}

TEST(vision_CameraCalibration, IntrinsicsRefuseTooFewViewsAndMixedSizes) {
  std::vector<cv::Mat> two = intrinsicViews(2);
  expectError([&] { calibrateIntrinsics(two, kSpec); }, {"found in 2 of 2 images", "at least 3"});
  const cv::Mat blank(kHeight, kWidth, CV_8UC3, cv::Scalar::all(128));
  std::vector<cv::Mat> some_blank = {two[0], blank, two[1], blank};
  expectError([&] { calibrateIntrinsics(some_blank, kSpec); }, {"found in 2 of 4 images", "images 1, 3"});
  cv::Mat small;
  cv::resize(two[1], small, cv::Size(320, 240));
  expectError([&] { calibrateIntrinsics({two[0], small}, kSpec); }, {"image 1 is 320x240", "image 0 is 640x480"});
  expectError([&] { calibrateIntrinsics({}, kSpec); }, {"no images"});
  expectError([&] { calibrateIntrinsics({two[0], cv::Mat()}, kSpec); }, {"image 1 is empty"});
  expectError([&] { calibrateIntrinsics(two, {8, 6, 0.025}); }, {"odd"});
}

TEST(vision_CameraCalibration, IntrinsicsRefuseAFitAboveTheRmsLimit) {
  IntrinsicsOptions strict;
  strict.max_rms_px = 0.01;  // far below what noisy corners allow
  expectError([&] { calibrateIntrinsics(intrinsicViews(4), kSpec, strict); },
              {"RMS reprojection error", "above the limit of 0.01 px", "worst view is image"});
}

TEST(vision_CameraCalibration, IntrinsicsRefuseViewsThatLeaveTheFocalLengthOpen) {
  // The board seen face-on from the same height each time: the focal length and the
  // distance cannot be told apart (OpenCV's fit makes fx about 2200 px here, with a small RMS).
  std::vector<cv::Mat> flat;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Isometry3d cam =
        cameraLookingAt(boardCentre() + Eigen::Vector3d(0.02 * (i % 2) - 0.01, 0.02 * (i / 2) - 0.01, 0), -90, 89.5,
                        0.6, 0);
    flat.push_back(render(trueCamera(cam), boardOnTable(0, 0, 0), 200 + i));
  }
  expectError([&] { calibrateIntrinsics(flat, kSpec); }, {"faces the camera the same way", "tilted"});
}

// ---- the camera on the table ----------------------------------------------------------------

// A camera over the table as a user would mount one, and a board lying at a marked spot.
const Eigen::Isometry3d kTableCamera = cameraLookingAt({0.05, 0.1, 0}, -70, 50, 0.75, 0);
const Eigen::Isometry3d kMarkedSpot = boardOnTable(-0.06, 0.02, 20);

TEST(vision_CameraCalibration, LocateCameraRecoversThePoseOfTheTableCamera) {
  const cv::Mat image = render(trueCamera(kTableCamera), kMarkedSpot, 7);
  const CalibratedCamera located = locateCamera(trueCalibration(), image, kSpec, kMarkedSpot);
  ASSERT_TRUE(located.base_from_camera);
  const Eigen::Isometry3d& found = *located.base_from_camera;
  const double position_mm = (found.translation() - kTableCamera.translation()).norm() * 1000;
  const double angle_deg = angleDeg(found.linear(), kTableCamera.linear());
  std::printf("locate (true intrinsics): position error %.3f mm, rotation error %.4f deg\n", position_mm, angle_deg);
  EXPECT_LT(position_mm, 2.0);
  EXPECT_LT(angle_deg, 0.2);
  // The rest of the calibration is carried over unchanged.
  EXPECT_EQ(located.fx_px, kFocalPx);
  EXPECT_EQ(located.name, "true");
}

TEST(vision_CameraCalibration, CalibratedIntrinsicsThenLocateCameraRecoverTheTruePose) {
  // The whole procedure a user follows: intrinsics from ten views, then the pose from the
  // board at the marked spot; every error of the intrinsics shows in the pose.
  const CalibratedCamera intrinsics = calibrateIntrinsics(intrinsicViews(10), kSpec);
  const CalibratedCamera located =
      locateCamera(intrinsics, render(trueCamera(kTableCamera), kMarkedSpot, 7), kSpec, kMarkedSpot);
  const Eigen::Isometry3d& found = *located.base_from_camera;
  const double position_mm = (found.translation() - kTableCamera.translation()).norm() * 1000;
  const double angle_deg = angleDeg(found.linear(), kTableCamera.linear());
  // Where the camera's ray through the image centre meets the table, by both cameras.
  const Eigen::Vector3d seen = *pixelToPlane(located, {kWidth / 2.0, kHeight / 2.0}, 0.0);
  CalibratedCamera truth = trueCalibration();
  truth.base_from_camera = kTableCamera;
  const Eigen::Vector3d true_seen = *pixelToPlane(truth, {kWidth / 2.0, kHeight / 2.0}, 0.0);
  const double table_mm = (seen - true_seen).norm() * 1000;
  std::printf("locate (calibrated intrinsics): position error %.3f mm, rotation error %.4f deg, "
              "table point under the image centre off by %.3f mm\n",
              position_mm, angle_deg, table_mm);
  EXPECT_LT(position_mm, 5.0);
  EXPECT_LT(angle_deg, 0.5);
  EXPECT_LT(table_mm, 2.0);
}

TEST(vision_CameraCalibration, LocateCameraRefusesAMissingBoardAnotherImageSizeAndAPoorFit) {
  const CalibratedCamera c = trueCalibration();
  const cv::Mat empty_table = render(trueCamera(kTableCamera), std::nullopt, 3);
  expectError([&] { locateCamera(c, empty_table, kSpec, kMarkedSpot); }, {"no 9 x 6 chessboard found"});
  cv::Mat small;
  cv::resize(render(trueCamera(kTableCamera), kMarkedSpot, 3), small, cv::Size(320, 240));
  expectError([&] { locateCamera(c, small, kSpec, kMarkedSpot); }, {"320x240", "640x480"});
  Eigen::Isometry3d mirror = kMarkedSpot;
  mirror.linear().col(2) *= -1;
  expectError([&] { locateCamera(c, small, kSpec, mirror); }, {"base_from_board", "not a rotation"});
  // Intrinsics of another camera, or a limit below what the corners reach: the pose is refused.
  const cv::Mat image = render(trueCamera(kTableCamera), kMarkedSpot, 3);
  CalibratedCamera wrong = c;
  wrong.fx_px = 300;  // against fy = 520
  expectError([&] { locateCamera(wrong, image, kSpec, kMarkedSpot); }, {"reproject with RMS", "intrinsics"});
  LocateOptions strict;
  strict.max_rms_px = 0.001;
  expectError([&] { locateCamera(c, image, kSpec, kMarkedSpot, strict); }, {"above the limit of 0.001 px"});
  EXPECT_NO_THROW(locateCamera(c, image, kSpec, kMarkedSpot));
}

// ---- pixels and table points ---------------------------------------------------------------

TEST(vision_CameraCalibration, PixelToPlaneAndProjectToPixelAgreeWithTheTrueCamera) {
  const simcam::PinholeCamera cam = trueCamera(kTableCamera);
  CalibratedCamera c = trueCalibration();
  c.base_from_camera = kTableCamera;
  for (double plane_z : {0.0, 0.12})
    for (double x = -0.2; x <= 0.2; x += 0.1)
      for (double y = -0.1; y <= 0.3; y += 0.1) {
        const Eigen::Vector3d p(x, y, plane_z);
        const Eigen::Vector2d truth = cam.project(p);
        const auto px = projectToPixel(c, p);
        ASSERT_TRUE(px);
        EXPECT_NEAR(px->x, truth.x(), 1e-9);
        EXPECT_NEAR(px->y, truth.y(), 1e-9);
        const auto back = pixelToPlane(c, {truth.x(), truth.y()}, plane_z);
        ASSERT_TRUE(back);
        EXPECT_LT((*back - p).norm(), 1e-9);
      }
}

TEST(vision_CameraCalibration, PixelToPlaneUndoesTheDistortionProjectToPixelApplies) {
  CalibratedCamera c = trueCalibration();
  c.base_from_camera = kTableCamera;
  c.k1 = -0.25;
  c.k2 = 0.08;
  c.p1 = 0.001;
  c.p2 = -0.0015;
  c.k3 = -0.01;
  const Eigen::Isometry3d camera_from_base = kTableCamera.inverse();
  cv::Vec3d rvec;
  cv::Matx33d R;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) R(r, k) = camera_from_base.linear()(r, k);
  cv::Rodrigues(R, rvec);
  const cv::Vec3d tvec(camera_from_base.translation().x(), camera_from_base.translation().y(),
                       camera_from_base.translation().z());
  double worst_px = 0, worst_m = 0;
  for (double x = -0.25; x <= 0.25; x += 0.05)
    for (double y = -0.15; y <= 0.35; y += 0.05) {
      const Eigen::Vector3d p(x, y, 0.0);
      const auto px = projectToPixel(c, p);
      ASSERT_TRUE(px);
      std::vector<cv::Point2d> cv_px;
      cv::projectPoints(std::vector<cv::Point3d>{{x, y, 0.0}}, rvec, tvec, c.cameraMatrix(), c.distortion(), cv_px);
      worst_px = std::max(worst_px, cv::norm(*px - cv_px[0]));
      const auto back = pixelToPlane(c, *px, 0.0);
      ASSERT_TRUE(back);
      worst_m = std::max(worst_m, (*back - p).norm());
    }
  EXPECT_LT(worst_px, 1e-6) << "projectToPixel differs from cv::projectPoints";
  EXPECT_LT(worst_m, 1e-6) << "pixelToPlane does not invert projectToPixel";
  // The distortion is not a rounding error: an image corner's ray hits the table far from
  // where the undistorted ray would.
  CalibratedCamera pinhole = c;
  pinhole.k1 = pinhole.k2 = pinhole.p1 = pinhole.p2 = pinhole.k3 = 0;
  EXPECT_GT((*pixelToPlane(c, {20, 460}, 0.0) - *pixelToPlane(pinhole, {20, 460}, 0.0)).norm(), 0.01);
}

TEST(vision_CameraCalibration, RaysThatMissThePlaneAndPointsBehindTheCameraHaveNoAnswer) {
  CalibratedCamera c = trueCalibration();
  // Level camera 0.5 m above the table looking along base +y: the image centre row's rays
  // are parallel to the table, the rows above the horizon rise.
  Eigen::Isometry3d level = Eigen::Isometry3d::Identity();
  level.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // camera x = base x, y = -base z, z = base y
  level.translation() = Eigen::Vector3d(0, 0, 0.5);
  c.base_from_camera = level;
  EXPECT_FALSE(pixelToPlane(c, {kWidth / 2.0, kHeight / 2.0}, 0.0));  // parallel
  EXPECT_FALSE(pixelToPlane(c, {kWidth / 2.0, 100}, 0.0));             // above the horizon
  const auto below = pixelToPlane(c, {kWidth / 2.0, 400}, 0.0);
  ASSERT_TRUE(below);
  EXPECT_NEAR(below->y(), 0.5 * kFocalPx / (400 - kHeight / 2.0), 1e-9);
  EXPECT_FALSE(pixelToPlane(c, {kWidth / 2.0, 400}, 1.0));  // a plane above the camera, ray going down
  EXPECT_FALSE(projectToPixel(c, Eigen::Vector3d(0, -1, 0.5)));  // behind the camera
  EXPECT_TRUE(projectToPixel(c, Eigen::Vector3d(0, 1, 0.5)));
  expectError([&] { pixelToPlane(c, {NAN, 3}, 0.0); }, {"not finite"});
  c.base_from_camera.reset();
  expectError([&] { pixelToPlane(c, {1, 2}, 0.0); }, {"no base_from_camera"});
  expectError([&] { projectToPixel(c, Eigen::Vector3d(0, 1, 0)); }, {"no base_from_camera"});
}

// ---- the file --------------------------------------------------------------------------------

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

CalibratedCamera exampleCalibration() {
  CalibratedCamera c = trueCalibration();
  c.name = "table-left";
  c.fx_px = 521.25;
  c.fy_px = 519.5;
  c.cx_px = 318.4;
  c.cy_px = 243.1;
  c.k1 = -0.21;
  c.k2 = 0.05;
  c.p1 = 0.0004;
  c.p2 = -0.0007;
  c.k3 = 0.001;
  c.rms_reprojection_px = 0.21;
  c.views = 14;
  c.base_from_camera = kTableCamera;
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
  flange.translation() = Eigen::Vector3d(0.03, -0.02, 0.06);
  flange.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  c.flange_from_camera = flange;
  return c;
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The example calibration's file text with `from` replaced by `to` (once; `from` must occur).
std::string exampleTextWith(const std::string& from, const std::string& to) {
  std::string text = toJson(toProto(exampleCalibration()));
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(vision_CameraCalibration, SaveAndLoadRoundTrip) {
  const std::string path = tmp("vision_calibration_roundtrip.json");
  const CalibratedCamera c = exampleCalibration();
  saveCalibration(path, c);
  const std::string text = readFile(path);
  // protobuf JSON with the .proto's field names, defaults written out.
  for (const char* key :
       {"\"intrinsics\"", "\"fx_px\"", "\"base_from_camera\"", "\"position_m\"", "\"qw\"", "\"rms_reprojection_px\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const CalibratedCamera back = loadCalibration(path);
  EXPECT_EQ(back.name, c.name);
  EXPECT_EQ(back.width_px, c.width_px);
  EXPECT_EQ(back.height_px, c.height_px);
  EXPECT_EQ(back.fx_px, c.fx_px);
  EXPECT_EQ(back.fy_px, c.fy_px);
  EXPECT_EQ(back.cx_px, c.cx_px);
  EXPECT_EQ(back.cy_px, c.cy_px);
  EXPECT_EQ(back.k1, c.k1);
  EXPECT_EQ(back.k2, c.k2);
  EXPECT_EQ(back.p1, c.p1);
  EXPECT_EQ(back.p2, c.p2);
  EXPECT_EQ(back.k3, c.k3);
  EXPECT_EQ(back.rms_reprojection_px, c.rms_reprojection_px);
  EXPECT_EQ(back.views, c.views);
  ASSERT_TRUE(back.base_from_camera && back.flange_from_camera);
  EXPECT_TRUE(back.base_from_camera->isApprox(*c.base_from_camera, 1e-12));
  EXPECT_TRUE(back.flange_from_camera->isApprox(*c.flange_from_camera, 1e-12));
  // A camera not yet located keeps no pose.
  CalibratedCamera bare = c;
  bare.base_from_camera.reset();
  bare.flange_from_camera.reset();
  saveCalibration(path, bare);
  EXPECT_EQ(readFile(path).find("base_from_camera"), std::string::npos);
  EXPECT_FALSE(loadCalibration(path).base_from_camera);
}

TEST(vision_CameraCalibration, LoadNamesTheFileAndTheFieldAtFault) {
  const std::string path = tmp("vision_calibration_bad.json");
  auto refusedText = [&](const std::string& text, std::vector<std::string> needles) {
    SCOPED_TRACE(needles.empty() ? text : needles[0]);
    write(path, text);
    needles.push_back(path);
    expectError([&] { loadCalibration(path); }, needles);
  };
  // The example's file message, changed by `edit`.
  auto refused = [&](const std::function<void(CameraCalibration&)>& edit, const std::vector<std::string>& needles) {
    CameraCalibration m = toProto(exampleCalibration());
    edit(m);
    refusedText(toJson(m), needles);
  };
  refusedText("{ \"intrinsics\": { \"width_px\": 640, ", {});  // not JSON
  refusedText(exampleTextWith("\"fx_px\": 521.25", "\"fx_px\": null"), {"intrinsics.fx_px is missing"});
  refusedText(exampleTextWith("\"fy_px\": 519.5", "\"fy_px\": 519.5, \"focal\": 3"), {"focal"});  // unknown
  refusedText(exampleTextWith("\"width_px\": 640", "\"width_px\": -640"), {"width_px"});
  refused([](auto& m) { m.clear_intrinsics(); }, {"intrinsics is missing"});
  refused([](auto& m) { m.mutable_intrinsics()->clear_fx_px(); }, {"intrinsics.fx_px is missing"});
  refused([](auto& m) { m.mutable_intrinsics()->clear_cy_px(); }, {"intrinsics.cy_px is missing"});
  refused([](auto& m) { m.mutable_intrinsics()->clear_height_px(); }, {"intrinsics.height_px is missing"});
  refused([](auto& m) { m.mutable_intrinsics()->set_fx_px(-521.25); },
          {"intrinsics.fx_px must be positive", "-521.25"});
  refused([](auto& m) { m.mutable_intrinsics()->set_fy_px(0); }, {"intrinsics.fy_px must be positive"});
  refused([](auto& m) { m.mutable_intrinsics()->set_cx_px(700); }, {"intrinsics.cx_px", "outside the image"});
  refused([](auto& m) { m.mutable_intrinsics()->set_cy_px(-1); }, {"intrinsics.cy_px", "outside the image"});
  refused([](auto& m) { m.mutable_intrinsics()->set_width_px(0); }, {"intrinsics.width_px"});
  refused([](auto& m) { m.mutable_intrinsics()->set_width_px(100000); }, {"intrinsics.width_px"});
  refused([](auto& m) { m.mutable_intrinsics()->set_k1(NAN); }, {"intrinsics.k1", "not a finite number"});
  refused([](auto& m) { m.mutable_intrinsics()->set_p2(INFINITY); }, {"intrinsics.p2", "not a finite number"});
  refused([](auto& m) { m.mutable_intrinsics()->set_rms_reprojection_px(-0.5); }, {"intrinsics.rms_reprojection_px"});
  refused([](auto& m) { m.mutable_base_from_camera()->set_qw(0.5); }, {"base_from_camera", "unit quaternion"});
  refused([](auto& m) { m.mutable_flange_from_camera()->set_qz(2); }, {"flange_from_camera", "unit quaternion"});
  refused([](auto& m) { m.mutable_base_from_camera()->clear_qx(); }, {"base_from_camera.qx is missing"});
  refused([](auto& m) { m.mutable_base_from_camera()->mutable_position_m()->clear_z(); },
          {"base_from_camera.position_m.z is missing"});
  refused([](auto& m) { m.mutable_base_from_camera()->clear_position_m(); },
          {"base_from_camera.position_m is missing"});
  refused([](auto& m) { m.mutable_flange_from_camera()->mutable_position_m()->set_x(NAN); },
          {"flange_from_camera.position_m.x", "not a finite number"});
  expectError([&] { loadCalibration(tmp("vision_no_such_calibration.json")); }, {"vision_no_such_calibration.json"});

  // What may be left out is: distortion, fit figures and poses. A quaternion written with four
  // decimals is taken and made exactly unit.
  write(path, R"({
    "intrinsics": { "width_px": 640, "height_px": 480, "fx_px": 520, "fy_px": 520, "cx_px": 320, "cy_px": 240 },
    "base_from_camera": { "position_m": { "x": 0.1, "y": -0.4, "z": 0.6 },
                          "qw": 0.3368, "qx": -0.9254, "qy": -0.1632, "qz": 0.0594 }
  })");
  const CalibratedCamera by_hand = loadCalibration(path);
  EXPECT_EQ(by_hand.fx_px, 520);
  EXPECT_EQ(by_hand.k1, 0);
  EXPECT_EQ(by_hand.views, 0);
  EXPECT_FALSE(by_hand.flange_from_camera);
  ASSERT_TRUE(by_hand.base_from_camera);
  const Eigen::Matrix3d R = by_hand.base_from_camera->linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(vision_CameraCalibration, AFailedSaveLeavesNoHalfWrittenFile) {
  // An invalid calibration is refused before anything is written: the old file stays.
  const std::string path = tmp("vision_calibration_keep.json");
  saveCalibration(path, exampleCalibration());
  const std::string before = readFile(path);
  CalibratedCamera bad = exampleCalibration();
  bad.fx_px = NAN;
  expectError([&] { saveCalibration(path, bad); }, {path, "fx_px"});
  bad = exampleCalibration();
  bad.base_from_camera->linear() *= 2;
  expectError([&] { saveCalibration(path, bad); }, {path, "base_from_camera"});
  EXPECT_EQ(readFile(path), before);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  // A write that fails at the rename (the path is a directory) leaves neither a file nor
  // the temporary beside it.
  const std::string dir = tmp("vision_calibration_dir.json");
  std::filesystem::create_directories(dir);
  expectError([&] { saveCalibration(dir, exampleCalibration()); }, {dir});
  EXPECT_TRUE(std::filesystem::is_directory(dir));
  EXPECT_FALSE(std::filesystem::exists(dir + ".tmp"));
  // A folder that does not exist: nothing is created.
  const std::string nowhere = tmp("vision_no_such_dir/calibration.json");
  expectError([&] { saveCalibration(nowhere, exampleCalibration()); }, {nowhere});
  EXPECT_FALSE(std::filesystem::exists(tmp("vision_no_such_dir")));
}

// ---- hand-eye --------------------------------------------------------------------------------

// The camera rides on the flange, looking along the flange's z, offset and turned a little.
Eigen::Isometry3d trueFlangeFromCamera() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0.04, -0.025, 0.07);
  t.linear() = (Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(6 * kDeg, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(-4 * kDeg, Eigen::Vector3d::UnitY())).toRotationMatrix();
  return t;
}

struct HandEyeViews {
  std::vector<cv::Mat> images;
  std::vector<Eigen::Isometry3d> base_from_flange;
};

// The arm holds the camera over the board from eight poses: round the board, 25-40° off
// vertical, rolled about the optical axis, so the flange turns about many axes.
HandEyeViews handEyeViews(const Eigen::Isometry3d& base_from_board) {
  const View poses[] = {{0, 60, 0.50, 0, 0, 0},     {60, 55, 0.55, 30, 20, -10}, {120, 65, 0.50, -25, -20, 15},
                        {180, 58, 0.55, 15, 0, 20}, {240, 62, 0.50, -35, 15, 0}, {300, 52, 0.55, 40, -15, -15},
                        {30, 70, 0.45, -10, 0, 0},  {210, 50, 0.60, 20, 0, -20}};
  const Eigen::Vector3d centre = base_from_board * (boardCentre() - Eigen::Vector3d(0, 0, kThicknessM));
  HandEyeViews v;
  uint64_t seed = 300;
  for (const View& p : poses) {
    const Eigen::Isometry3d camera =
        cameraLookingAt(centre, p.azimuth_deg, p.elevation_deg, p.distance_m, p.roll_deg) *
        Eigen::AngleAxisd(-std::atan(p.du_px / kFocalPx), Eigen::Vector3d::UnitY()) *
        Eigen::AngleAxisd(std::atan(p.dv_px / kFocalPx), Eigen::Vector3d::UnitX());
    v.base_from_flange.push_back(camera * trueFlangeFromCamera().inverse());
    v.images.push_back(render(trueCamera(camera), base_from_board, seed++));
  }
  return v;
}

TEST(vision_HandEyeCalibration, RecoversWhereTheCameraSitsOnTheFlange) {
  const Eigen::Isometry3d board_pose = boardOnTable(0.1, -0.05, -30);
  const HandEyeViews v = handEyeViews(board_pose);
  const HandEyeCalibration he = calibrateHandEye(trueCalibration(), v.images, v.base_from_flange, kSpec);
  const double position_mm = (he.flange_from_camera.translation() - trueFlangeFromCamera().translation()).norm() * 1000;
  const double angle_deg = angleDeg(he.flange_from_camera.linear(), trueFlangeFromCamera().linear());
  const double board_mm = (he.base_from_board.translation() - board_pose.translation()).norm() * 1000;
  std::printf("hand-eye: flange_from_camera off by %.3f mm, %.4f deg; board off by %.3f mm, %.4f deg; spread "
              "%.3f mm, %.4f deg over %d views\n",
              position_mm, angle_deg, board_mm, angleDeg(he.base_from_board.linear(), board_pose.linear()),
              he.position_spread_m * 1000, he.rotation_spread_rad / kDeg, he.views);
  EXPECT_EQ(he.views, 8);
  EXPECT_LT(position_mm, 3.0);
  EXPECT_LT(angle_deg, 0.5);
  EXPECT_LT(board_mm, 3.0);
  EXPECT_LT(he.position_spread_m, 0.003);
  EXPECT_LT(he.rotation_spread_rad, 0.5 * kDeg);
  // With the result the hand camera sees the board where it lies.
  CalibratedCamera hand = trueCalibration();
  hand.flange_from_camera = he.flange_from_camera;
  const CalibratedCamera at0 = cameraAtFlangePose(hand, v.base_from_flange[0]);
  const auto px = projectToPixel(at0, board_pose.translation());
  const Eigen::Vector2d truth =
      trueCamera(v.base_from_flange[0] * trueFlangeFromCamera()).project(board_pose.translation());
  ASSERT_TRUE(px);
  EXPECT_LT(std::hypot(px->x - truth.x(), px->y - truth.y()), 3.0);
}

TEST(vision_HandEyeCalibration, RefusesMismatchedInputsAndMotionsAboutOneAxis) {
  const Eigen::Isometry3d board_pose = boardOnTable(0.1, -0.05, -30);
  HandEyeViews v = handEyeViews(board_pose);
  const CalibratedCamera c = trueCalibration();
  expectError([&] { calibrateHandEye(c, v.images, {v.base_from_flange.begin(), v.base_from_flange.end() - 1}, kSpec); },
              {"8 images but 7 flange poses"});
  std::vector<Eigen::Isometry3d> bent = v.base_from_flange;
  bent[2].linear() *= 1.1;
  expectError([&] { calibrateHandEye(c, v.images, bent, kSpec); }, {"base_from_flange[2]", "not a rotation"});
  // Poses that only turn about one axis (base z) cannot fix the camera's offset along it.
  std::vector<Eigen::Isometry3d> about_z;
  for (size_t i = 0; i < v.images.size(); ++i)
    about_z.push_back(Eigen::Isometry3d(Eigen::AngleAxisd(0.3 * double(i), Eigen::Vector3d::UnitZ())) *
                      v.base_from_flange[0]);
  expectError([&] { calibrateHandEye(c, v.images, about_z, kSpec); }, {"two different axes"});
  // Boards found in too few images.
  const cv::Mat blank(kHeight, kWidth, CV_8UC3, cv::Scalar::all(128));
  std::vector<cv::Mat> mostly_blank = {v.images[0], blank, v.images[1], blank};
  expectError([&] {
    calibrateHandEye(c, mostly_blank, {v.base_from_flange.begin(), v.base_from_flange.begin() + 4}, kSpec);
  }, {"found in 2 of 4 images"});
}

TEST(vision_CameraCalibration, CameraAtFlangePoseNeedsAHandCamera) {
  CalibratedCamera c = trueCalibration();
  expectError([&] { cameraAtFlangePose(c, Eigen::Isometry3d::Identity()); }, {"no flange_from_camera"});
  c.flange_from_camera = trueFlangeFromCamera();
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
  flange.translation() = Eigen::Vector3d(0.3, 0.1, 0.4);
  const CalibratedCamera at = cameraAtFlangePose(c, flange);
  EXPECT_TRUE(at.base_from_camera->isApprox(flange * trueFlangeFromCamera(), 1e-12));
}

}  // namespace
}  // namespace apprentice::vision
