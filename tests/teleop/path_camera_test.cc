// The scene camera placed over a teleoperation path, its scene and its calibration board.
#include "host/teleop/path_camera.h"

#include <gtest/gtest.h>

#include "host/fixture/scenario.h"
#include "host/robot/demo.h"
#include "host/teleop/teleop_view.h"
#include "tests/common/expect_error.h"
#include "tests/teleop/test_camera.h"

namespace apprentice::teleop {
namespace {

std::vector<Eigen::Vector3d> obstacleWatched() {
  const fixture::Scenario s = fixture::builtinScenario("obstacle");
  std::vector<Eigen::Vector3d> w = s.waypoints_m;
  w.insert(w.end(), s.detour_m.begin(), s.detour_m.end());
  return w;
}

TEST(TeleopPathCamera, SeesTheWholePathWithImageRightAlongXAndUpAlongY) {
  for (const auto& path : {fixture::builtinScenario("following").waypoints_m,
                           fixture::builtinScenario("changed").waypoints_m, obstacleWatched()}) {
    const auto cam = test::calibrationOf(cameraOverPath(path));
    for (const auto& px : projectToImage(cam, path)) {
      ASSERT_TRUE(px.has_value());
      EXPECT_GT(px->x, 40);
      EXPECT_LT(px->x, cam.width_px - 40);
      EXPECT_GT(px->y, 40);
      EXPECT_LT(px->y, cam.height_px - 40);
    }
    const Eigen::Vector3d p = path.front();
    const auto px = projectToImage(cam, {p, p + Eigen::Vector3d(0.05, 0, 0), p + Eigen::Vector3d(0, 0.05, 0)});
    EXPECT_GT(px[1]->x - px[0]->x, 20);
    EXPECT_NEAR(px[1]->y, px[0]->y, 1e-6);
    EXPECT_LT(px[2]->y - px[0]->y, -10);
  }
}

TEST(TeleopPathCamera, TheSceneHasThatCameraATableUnderThePathAndTheBoardInView) {
  const auto path = obstacleWatched();
  const sim::Scene s = sceneForPath(robot::demoScene(), path);
  ASSERT_EQ(s.cameras_size(), 1);
  EXPECT_EQ(s.cameras(0).name(), "scene");
  ASSERT_EQ(s.initial_joints_rad_size(), 6);
  EXPECT_EQ(s.objects_size(), robot::demoScene().objects_size());
  const auto& t = s.table();
  auto onTable = [&](double x, double y) {
    return std::abs(x - t.center_m().x()) <= 0.5 * t.size_m().x() && std::abs(y - t.center_m().y()) <= 0.5 * t.size_m().y();
  };
  for (const auto& p : path) EXPECT_TRUE(onTable(p.x(), p.y()));
  // The demo table is kept where it was (widened, never narrowed).
  EXPECT_TRUE(onTable(-0.95, -0.55));
  const robot::CameraSetupOptions o = calibrationForPath(path);
  const double w = (o.board.cols + 1) * o.board.square_m, h = (o.board.rows + 1) * o.board.square_m;
  const auto cam = test::calibrationOf(s.cameras(0));
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(o.board_x_m, o.board_y_m, 0), Eigen::Vector3d(o.board_x_m + w, o.board_y_m + h, 0)}) {
    EXPECT_TRUE(onTable(c.x(), c.y()));
    const auto px = projectToImage(cam, {c});
    ASSERT_TRUE(px[0].has_value());
    EXPECT_GT(px[0]->x, 0);
    EXPECT_LT(px[0]->x, cam.width_px);
    EXPECT_GT(px[0]->y, 0);
    EXPECT_LT(px[0]->y, cam.height_px);
  }
}

TEST(TeleopPathCamera, RefusesAPathItCannotWatch) {
  apprentice::test::expectErrorNaming([] { cameraOverPath({{0.4, 0, 0.1}}); }, "at least two points");
  apprentice::test::expectErrorNaming([] { cameraOverPath({{0.4, 0, 0.1}, {NAN, 0, 0}}); }, "not finite");
}

}  // namespace
}  // namespace apprentice::teleop
