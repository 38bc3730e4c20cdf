// Table perception against the simulator: objects learned alone on the empty table from the
// scene camera (the arm turned out of view), then found at random placements and compared
// with SimWorld's ground truth; the camera calibrated as a user would; bad model files,
// images and calibrations refused by name.
#include "host/vision/table_perception.h"

#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/files.h"
#include "tests/common/expect_error.h"
#include "host/vision/chessboard.h"
#include "tests/vision/table_scenes.h"

namespace apprentice::vision {
namespace {

using namespace table_scenes;

using apprentice::test::expectErrorIn;

std::string tempDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("apprentice_table_perception_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

struct World {
  sim::SimWorld world;
  sim::SimCameras cameras;
  CalibratedCamera truth;
  World() {
    renderScene(world, cameras, emptyScene());
    truth = calibrationFromSpec(sceneCameraTruth(cameras, world));
  }
};

std::vector<ObjectKind> kindsNamed(const std::vector<std::string>& names) {
  std::vector<ObjectKind> out;
  for (const auto& k : objectSet())
    if (std::find(names.begin(), names.end(), k.name) != names.end()) out.push_back(k);
  return out;
}

const PerceivedObject* find(const std::vector<PerceivedObject>& seen, const std::string& name) {
  for (const auto& s : seen)
    if (s.name == name) return &s;
  return nullptr;
}

// Errors of the perceived poses against the world's truth, over seeds [first, last].
struct Errors {
  std::vector<double> position_mm, angle_deg;
  int placements = 0, found = 0;
};

Errors measure(World& w, const CalibratedCamera& cal, const std::vector<ObjectKind>& kinds,
               const std::vector<TableObject>& objects, uint64_t first, uint64_t last) {
  Errors e;
  for (uint64_t seed = first; seed <= last; ++seed) {
    const cv::Mat image = renderScene(w.world, w.cameras, placementScene(kinds, randomPlacement(kinds, seed)));
    const auto seen = perceiveTableObjects(cal, image, objects);
    const auto truth = w.world.objectPoses();
    for (size_t i = 0; i < kinds.size(); ++i) {
      ++e.placements;
      const PerceivedObject* p = find(seen, kinds[i].name);
      if (!p) continue;
      ++e.found;
      const auto& t = truth[i].pose();
      e.position_mm.push_back(std::hypot(p->x_m - t.position_m().x(), p->y_m - t.position_m().y()) * 1000);
      e.angle_deg.push_back(angleErrorDeg(p->theta_deg, yawDeg(t)));
    }
  }
  return e;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
double maxOf(const std::vector<double>& v) { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }

/// The targets: median at most 5 mm and 3 degrees; here every error (not only the
/// 95th percentile) within 15 mm and 8 degrees.
void expectWithinTargets(const Errors& e) {
  EXPECT_LE(median(e.position_mm), 5.0);
  EXPECT_LE(median(e.angle_deg), 3.0);
  EXPECT_LE(maxOf(e.position_mm), 15.0);
  EXPECT_LE(maxOf(e.angle_deg), 8.0);
}

// ---- the rigid fit -------------------------------------------------------------------------

TEST(TablePerception, RigidFitRecoversAKnownMotion) {
  std::vector<cv::Point2d> p{{0, 0}, {0.1, 0}, {0.03, 0.07}, {-0.05, 0.02}}, q;
  const double th = 2.1, c = std::cos(th), s = std::sin(th);
  for (const auto& a : p) q.emplace_back(c * a.x - s * a.y - 0.4, s * a.x + c * a.y + 0.15);
  const cv::Vec3d m = fitRigid2d(p, q);
  EXPECT_NEAR(m[0], -0.4, 1e-12);
  EXPECT_NEAR(m[1], 0.15, 1e-12);
  EXPECT_NEAR(m[2], th, 1e-12);
  expectErrorIn([&] { fitRigid2d({{0, 0}}, {{0, 0}}); }, {"at least 2"});
}

// ---- learning ------------------------------------------------------------------------------

TEST(TablePerception, LearnedFeaturesLieOnTheObjectsSurface) {
  World w;
  const auto kinds = kindsNamed({"book", "can"});
  const auto objects = learnObjectSet(w.truth, kinds);
  ASSERT_EQ(objects.size(), 2u);
  // The book's features are on its top (z = height) or its visible sides, within its extents.
  const auto& book = objects[0];
  int on_top = 0;
  for (const auto& p : book.allObjectPoints()) {
    EXPECT_LE(std::abs(p.x), book.solid.x_m / 2 + 1e-6);
    EXPECT_LE(std::abs(p.y), book.solid.y_m / 2 + 1e-6);
    EXPECT_GE(p.z, -1e-6);
    EXPECT_LE(p.z, book.solid.z_m + 1e-6);
    if (std::abs(p.z - book.solid.z_m) < 1e-6) ++on_top;
  }
  EXPECT_GT(on_top, 50);
  // The can's are on its wrap, all round it over the eight views, or on its cap: the cap
  // is plain, but SIFT finds a few coarse blobs there (the disc against the wrap's rim).
  const auto& can = objects[1];
  EXPECT_EQ(can.views.size(), 8u);
  double min_angle = 1e9, max_angle = -1e9;
  int on_wrap = 0, total = 0;
  for (const auto& p : can.allObjectPoints()) {
    ++total;
    const double rho = std::hypot(p.x, p.y);
    if (std::abs(rho - can.solid.x_m / 2) < 1e-5) {
      ++on_wrap;
      const double a = std::atan2(p.y, p.x);
      min_angle = std::min(min_angle, a);
      max_angle = std::max(max_angle, a);
    } else {
      EXPECT_NEAR(p.z, can.solid.z_m, 1e-6) << "a point neither on the wrap nor on the cap";
      EXPECT_LE(rho, can.solid.x_m / 2);
    }
  }
  EXPECT_GT(on_wrap, 0.8 * total);
  EXPECT_LT(min_angle, -2.5);
  EXPECT_GT(max_angle, 2.5);
}

// ---- perception ----------------------------------------------------------------------------

// The ctest version of perception_report: the full object set at seeds 1-3 (15 object
// placements, from the tuning seeds), against the targets for perceived poses.
TEST(TablePerception, FindsEveryObjectAtRandomPlacementsWithinTheTargets) {
  World w;
  const auto kinds = objectSet();
  const auto objects = learnObjectSet(w.truth, kinds);
  const Errors e = measure(w, w.truth, kinds, objects, 1, 3);
  ASSERT_EQ(e.placements, 15);
  // Every box is found; the can (features on a curved wrap only) may be missed.
  EXPECT_GE(e.found, 12);
  expectWithinTargets(e);
}

TEST(TablePerception, ObjectsNotOnTheTableAreLeftOut) {
  World w;
  const auto kinds = kindsNamed({"book", "graffiti", "baboon-box"});
  const auto objects = learnObjectSet(w.truth, kinds);
  // Only the book is put down.
  sim::Scene s = emptyScene();
  *s.add_objects() = sceneObject(kinds[0], {-0.35, 0.05, 30});
  const auto seen = perceiveTableObjects(w.truth, renderScene(w.world, w.cameras, s), objects);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0].name, "book");
  EXPECT_NEAR(seen[0].x_m, -0.35, 0.005);
  EXPECT_NEAR(seen[0].y_m, 0.05, 0.005);
  EXPECT_NEAR(seen[0].theta_deg, 30, 3);
  // The empty table shows none of them.
  EXPECT_TRUE(perceiveTableObjects(w.truth, renderScene(w.world, w.cameras, emptyScene()), objects).empty());
}

// ---- calibrated as a user would ------------------------------------------------------------

sim::Pose3 poseOf(const Eigen::Isometry3d& t) {
  sim::Pose3 p;
  p.mutable_position_m()->set_x(t.translation().x());
  p.mutable_position_m()->set_y(t.translation().y());
  p.mutable_position_m()->set_z(t.translation().z());
  const Eigen::Quaterniond q(t.linear());
  p.set_qw(q.w());
  p.set_qx(q.x());
  p.set_qy(q.y());
  p.set_qz(q.z());
  return p;
}

TEST(TablePerception, CameraCalibratedByAUserLocatesObjectsAsWell) {
  World w;
  const sim::CameraSpec spec = sceneCameraTruth(w.cameras, w.world);
  const Eigen::Isometry3d cam = *w.truth.base_from_camera;
  // A 10 x 7-square board (9 x 6 inner corners) held up at ten tilted poses before the
  // camera, then laid flat on the table at a marked spot.
  const ChessboardSpec board{9, 6, 0.025};
  sim::CalibrationTarget target;
  target.set_squares_x(10);
  target.set_squares_y(7);
  target.set_square_m(board.square_m);
  struct Held { double dx, dy, d, tilt_x_deg, tilt_y_deg, roll_deg; };
  const Held held[] = {{0, 0, 0.65, 25, 0, 0},        {0.12, 0.08, 0.75, -20, 20, 10}, {-0.12, 0.08, 0.7, 15, -25, -10},
                       {0.12, -0.08, 0.8, -25, -15, 5}, {-0.12, -0.08, 0.75, 20, 20, -5}, {0, 0.1, 0.7, 0, 30, 15},
                       {0, -0.1, 0.7, 30, 0, -15},      {0.1, 0, 0.85, -15, -30, 0},      {-0.1, 0, 0.8, 30, 15, 20},
                       {0, 0, 0.6, -30, 10, -20}};
  std::vector<cv::Mat> views;
  for (const Held& h : held) {
    const Eigen::Isometry3d pose = cam * Eigen::Translation3d(h.dx, h.dy, h.d) *
                                   Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(h.tilt_x_deg * kPi / 180, Eigen::Vector3d::UnitX()) *
                                   Eigen::AngleAxisd(h.tilt_y_deg * kPi / 180, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(h.roll_deg * kPi / 180, Eigen::Vector3d::UnitZ());
    *target.mutable_pose() = poseOf(pose);
    w.cameras.showTarget(target);
    views.push_back(w.cameras.render("scene", w.world).bgr);
  }
  CalibratedCamera cal = calibrateIntrinsics(views, board);
  EXPECT_NEAR(cal.fx_px, spec.fx(), 0.01 * spec.fx());
  EXPECT_NEAR(cal.fy_px, spec.fy(), 0.01 * spec.fy());
  EXPECT_NEAR(cal.cx_px, spec.cx(), 5);
  EXPECT_NEAR(cal.cy_px, spec.cy(), 5);
  EXPECT_NEAR(cal.k1, spec.k1(), 0.03);
  // The board flat on the table, printed side up, its centre at (-0.45, -0.05) and turned by
  // 20 degrees: the target's pose is its top face's centre; the board frame's origin is the
  // inner corner beside the lower-left black square, 4 squares left of and 2.5 below it.
  Eigen::Isometry3d on_table = Eigen::Isometry3d::Identity();
  on_table.translation() = Eigen::Vector3d(-0.45, -0.05, 0.002);
  on_table.linear() = Eigen::AngleAxisd(20 * kPi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  *target.mutable_pose() = poseOf(on_table);
  w.cameras.showTarget(target);
  const cv::Mat flat = w.cameras.render("scene", w.world).bgr;
  w.cameras.showTarget(sim::CalibrationTarget());
  const Eigen::Isometry3d base_from_board =
      on_table * Eigen::Translation3d(-4 * board.square_m, -2.5 * board.square_m, 0);
  cal = locateCamera(cal, flat, board, base_from_board);
  EXPECT_LT((cal.base_from_camera->translation() - cam.translation()).norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(cal.base_from_camera->linear().transpose() * cam.linear()).angle() * 180 / kPi, 0.5);
  // Learned and perceived with the user's calibration: the boxes at two placements.
  const auto kinds = kindsNamed({"book", "graffiti", "fruit-box", "baboon-box"});
  const auto objects = learnObjectSet(cal, kinds);
  const Errors e = measure(w, cal, kinds, objects, 1, 2);
  EXPECT_EQ(e.found, e.placements);
  expectWithinTargets(e);
}

// ---- files ---------------------------------------------------------------------------------

TEST(TablePerception, ModelFilesRoundTripAndAFolderIsASet) {
  World w;
  const auto kinds = kindsNamed({"book", "baboon-box"});
  const auto objects = learnObjectSet(w.truth, kinds);
  const std::string dir = tempDir("set");
  for (const auto& o : objects) saveTableObject(dir + "/" + tableObjectFileName(o.name), o);
  const auto loaded = loadTableObjects(dir);
  ASSERT_EQ(loaded.size(), 2u);
  EXPECT_EQ(loaded[0].name, "baboon-box");  // sorted by file name
  EXPECT_EQ(loaded[1].name, "book");
  const cv::Mat image = renderScene(w.world, w.cameras, placementScene(kinds, randomPlacement(kinds, 7)));
  const auto a = perceiveTableObjects(w.truth, image, objects);
  const auto b = perceiveTableObjects(w.truth, image, loaded);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (const auto& p : a) {
    const PerceivedObject* q = find(b, p.name);
    ASSERT_NE(q, nullptr);
    EXPECT_NEAR(p.x_m, q->x_m, 1e-6);
    EXPECT_NEAR(p.y_m, q->y_m, 1e-6);
    EXPECT_NEAR(p.theta_deg, q->theta_deg, 1e-4);
    EXPECT_EQ(p.inliers, q->inliers);
  }
  // The same name twice in a set is refused.
  saveTableObject(dir + "/copy" + tableObjectFileName("book"), objects[0]);
  expectErrorIn([&] { loadTableObjects(dir); }, {"'book'", "also in"});
  std::filesystem::remove_all(dir);
}

TEST(TablePerception, BadModelFilesAreRefusedByFileAndField) {
  World w;
  const auto objects = learnObjectSet(w.truth, kindsNamed({"baboon-box"}));
  const std::string dir = tempDir("bad");
  const std::string path = dir + "/" + tableObjectFileName("baboon-box");
  // Not a protobuf at all.
  writeFileAtomic(path, "this is not a model");
  expectErrorIn([&] { loadTableObject(path); }, {path});
  // A field missing.
  TableObjectModel m = toProto(objects[0]);
  m.mutable_size_m()->clear_z();
  writeProtoFile(path, m);
  expectErrorIn([&] { loadTableObject(path); }, {path, "size_m.z"});
  m = toProto(objects[0]);
  m.mutable_views(0)->mutable_known_pose()->clear_theta_deg();
  writeProtoFile(path, m);
  expectErrorIn([&] { loadTableObject(path); }, {path, "views[0].known_pose.theta_deg"});
  m = toProto(objects[0]);
  m.mutable_views(0)->mutable_object_z_m()->RemoveLast();
  writeProtoFile(path, m);
  expectErrorIn([&] { loadTableObject(path); }, {path, "views[0].object_z_m"});
  m = toProto(objects[0]);
  m.clear_appearance();
  writeProtoFile(path, m);
  expectErrorIn([&] { loadTableObject(path); }, {path, "appearance"});
  // A stored point off the object.
  m = toProto(objects[0]);
  m.mutable_views(0)->set_object_z_m(0, 1.0f);
  writeProtoFile(path, m);
  expectErrorIn([&] { loadTableObject(path); }, {path, "off the object"});
  // An empty folder is not a set.
  std::filesystem::remove(path);
  expectErrorIn([&] { loadTableObjects(dir); }, {dir, "no table object models"});
  std::filesystem::remove_all(dir);
}

TEST(TablePerception, BadImagesAndCalibrationsAreRefused) {
  World w;
  const auto kinds = kindsNamed({"baboon-box"});
  const auto objects = learnObjectSet(w.truth, kinds);
  const cv::Mat image = renderScene(w.world, w.cameras, placementScene(kinds, randomPlacement(kinds, 1)));
  cv::Mat small;
  cv::resize(image, small, cv::Size(320, 240));
  expectErrorIn([&] { perceiveTableObjects(w.truth, small, objects); }, {"320x240", "640x480"});
  cv::Mat gray(480, 640, CV_8U, cv::Scalar(0));
  expectErrorIn([&] { perceiveTableObjects(w.truth, gray, objects); }, {"8-bit colour"});
  CalibratedCamera unlocated = w.truth;
  unlocated.base_from_camera.reset();
  expectErrorIn([&] { perceiveTableObjects(unlocated, image, objects); }, {"base_from_camera"});
  const cv::Mat background = renderScene(w.world, w.cameras, emptyScene());
  expectErrorIn([&] { learnTableObject(unlocated, background, image, {-0.45, -0.05, 0}, kinds[0].solid, "x"); },
                {"base_from_camera"});
  expectErrorIn([&] { learnTableObject(w.truth, small, image, {-0.45, -0.05, 0}, kinds[0].solid, "x"); },
                {"background image", "320x240"});
  expectErrorIn(
      [&] { learnTableObject(w.truth, background, image, {-0.45, -0.05, 0}, {TableObjectSolid::Shape::kBox, 0.1, -1, 0.05}, "x"); },
      {"size_m.y"});
  // Two objects of one name in the set.
  expectErrorIn([&] { perceiveTableObjects(w.truth, image, {objects[0], objects[0]}); }, {"two objects", "baboon-box"});
}

}  // namespace
}  // namespace apprentice::vision
