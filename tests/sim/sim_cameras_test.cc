// The board's cameras render the live world: objects where Simbody has them, with their
// textures, the arm, a calibration target; the lens distortion follows OpenCV's model; bad
// scenes and cameras are refused with the old ones kept.
#include "sim/board/sim_cameras.h"

#include <cmath>
#include <cstdlib>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "tests/sim/test_objects.h"

namespace apprentice::sim {
namespace {

using testing::restingObject;

/// Saves an image when APPRENTICE_TEST_IMAGES names a folder (to look at the renders).
void dump(const std::string& name, const cv::Mat& image) {
  if (const char* dir = std::getenv("APPRENTICE_TEST_IMAGES")) cv::imwrite(std::string(dir) + "/" + name, image);
}

Scene tableScene() {
  Scene s = defaultScene();
  SceneObject box = restingObject("box", SceneObject::SHAPE_BOX, -0.45, -0.10, 0.07, 0.05, 0.10, 0.25);
  box.set_texture("opencv:box.png");
  box.set_texture_top("opencv:fruits.jpg");
  *s.add_objects() = box;
  SceneObject can = restingObject("can", SceneObject::SHAPE_CYLINDER, -0.35, 0.10, 0.066, 0.0, 0.12, 0.3);
  can.set_texture("opencv:smarties.png");
  *s.add_objects() = can;
  SceneObject block = restingObject("block", SceneObject::SHAPE_BOX, -0.58, 0.02, 0.06, 0.06, 0.06, 0.2);
  block.set_color("#30a040");
  *s.add_objects() = block;
  s.mutable_table()->set_texture("opencv:aloeL.jpg");
  s.mutable_table()->set_texture_m_per_px(0.0008);
  return s;
}

Eigen::Isometry3d isometry(const Pose3& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p.qw(), p.qx(), p.qy(), p.qz()).toRotationMatrix();
  X.translation() << p.position_m().x(), p.position_m().y(), p.position_m().z();
  return X;
}

/// Pixel of a base-frame point in a camera, with the camera's distortion (OpenCV's model).
cv::Point2d project(const CameraSpec& c, const Eigen::Vector3d& p_base) {
  const Eigen::Vector3d p = isometry(c.pose()).inverse() * p_base;
  std::vector<cv::Point3d> in{{p.x(), p.y(), p.z()}};
  std::vector<cv::Point2d> out;
  const cv::Matx33d K(c.fx(), 0, c.cx(), 0, c.fy(), c.cy(), 0, 0, 1);
  cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::Vec<double, 5>(c.k1(), c.k2(), 0, 0, 0), out);
  return out[0];
}

/// A world with a scene and the board's cameras on it.
struct Rig {
  explicit Rig(const Scene& scene) {
    world.loadScene(scene);
    cameras.loadScene(world.scene());
  }
  /// One frame of `camera`, saved for a look when APPRENTICE_TEST_IMAGES is set.
  camera::RenderOutput shot(const std::string& camera) {
    camera::RenderOutput out = cameras.render(camera, world);
    dump(camera + ".png", out.bgr);
    return out;
  }
  SimWorld world;
  SimCameras cameras;
};

const CameraSpec& named(const std::vector<CameraSpec>& cameras, const std::string& name) {
  for (const CameraSpec& c : cameras)
    if (c.name() == name) return c;
  throw Error("no camera " + name);
}

TEST(SimCameras, SceneCameraSeesEachObjectWhereTheWorldHasIt) {
  Rig rig(tableScene());
  const camera::RenderOutput out = rig.shot("scene");
  const SimWorld& world = rig.world;
  SimCameras& cameras = rig.cameras;
  ASSERT_EQ(out.bgr.cols, 640);
  ASSERT_EQ(out.bgr.rows, 480);
  const CameraSpec spec = named(cameras.truth(world), "scene");  // a copy: truth() returns a new vector
  for (int i = 0; i < world.scene().objects_size(); ++i) {
    const RigidPose p = world.objectPose(world.scene().objects(i).name());
    const double top_z = p.position_m[2] + world.scene().objects(i).size_m().z() / 2;
    const cv::Point2d px = project(spec, {p.position_m[0], p.position_m[1], top_z});
    ASSERT_TRUE(px.inside(cv::Rect2d(0, 0, 640, 480))) << world.scene().objects(i).name();
    EXPECT_EQ(out.object_index.at<int16_t>(int(px.y), int(px.x)), i) << world.scene().objects(i).name();
  }
  // The textures are on: the box's top shows the photograph, not a flat colour.
  cv::Mat box_mask = out.object_index == 0;
  cv::Scalar mean, stddev;
  cv::meanStdDev(out.bgr, mean, stddev, box_mask);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 40.0);
  EXPECT_GT(cv::countNonZero(box_mask), 1500);
}

TEST(SimCameras, WristCameraRidesOnTheFlangeAndSeesTheJaws) {
  Rig rig(tableScene());
  const camera::RenderOutput out = rig.shot("wrist");
  const SimWorld& world = rig.world;
  SimCameras& cameras = rig.cameras;
  // The true pose is the flange's pose times the mount.
  const CameraSpec mount = named(cameras.cameras(), "wrist");
  const CameraSpec truth = named(cameras.truth(world), "wrist");
  const RigidPose f = world.flangePose();
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();
  flange.linear() = Eigen::Quaterniond(f.quaternion[0], f.quaternion[1], f.quaternion[2], f.quaternion[3]).toRotationMatrix();
  flange.translation() << f.position_m[0], f.position_m[1], f.position_m[2];
  const Eigen::Isometry3d expected = flange * isometry(mount.pose());
  EXPECT_LT((isometry(truth.pose()).translation() - expected.translation()).norm(), 1e-9);
  EXPECT_LT((isometry(truth.pose()).linear() - expected.linear()).norm(), 1e-9);
  // The jaws (dark grey) fill part of the lower image: the camera looks past them.
  cv::Mat dark;
  cv::inRange(out.bgr, cv::Scalar(0, 0, 0), cv::Scalar(90, 90, 90), dark);
  EXPECT_GT(cv::countNonZero(dark), 500);
}

TEST(SimCameras, DistortionFollowsOpenCvsModel) {
  Rig rig(defaultScene());
  SimWorld& world = rig.world;
  SimCameras& cameras = rig.cameras;
  const CameraSpec spec = named(cameras.truth(world), "scene");
  ASSERT_NE(spec.k1(), 0.0);
  // A 9 x 7 chessboard held up before the scene camera, tilted.
  CalibrationTarget target;
  target.set_squares_x(9);
  target.set_squares_y(7);
  target.set_square_m(0.03);
  const Eigen::Isometry3d cam = isometry(spec.pose());
  Eigen::Isometry3d board = cam * Eigen::Translation3d(0.08, 0.05, 0.6) *
                            Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                            Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY());
  const Eigen::Quaterniond q(board.linear());
  target.mutable_pose()->mutable_position_m()->set_x(board.translation().x());
  target.mutable_pose()->mutable_position_m()->set_y(board.translation().y());
  target.mutable_pose()->mutable_position_m()->set_z(board.translation().z());
  target.mutable_pose()->set_qw(q.w());
  target.mutable_pose()->set_qx(q.x());
  target.mutable_pose()->set_qy(q.y());
  target.mutable_pose()->set_qz(q.z());
  cameras.showTarget(target);
  const camera::RenderOutput out = cameras.render("scene", world);
  dump("target.png", out.bgr);
  cv::Mat gray;
  cv::cvtColor(out.bgr, gray, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> corners;
  ASSERT_TRUE(cv::findChessboardCorners(gray, cv::Size(8, 6), corners));
  cv::cornerSubPix(gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 40, 0.01));
  // Every detected corner lies on the projection of some true inner corner.
  double worst = 0;
  for (const cv::Point2f& c : corners) {
    double nearest = 1e9;
    for (int j = 1; j < 7; ++j)
      for (int i = 1; i < 9; ++i) {
        const Eigen::Vector3d p = board * Eigen::Vector3d((i - 4.5) * 0.03, (3.5 - j) * 0.03, 0.0);
        nearest = std::min(nearest, cv::norm(project(spec, p) - cv::Point2d(c)));
      }
    worst = std::max(worst, nearest);
  }
  EXPECT_LT(worst, 0.25);  // px; measured 0.1 (noise, blur, k1 = -0.06, k2 = 0.02)
}

TEST(SimCameras, BadTexturesColoursAndCamerasAreRefusedAndTheOldSceneStays) {
  Rig rig(tableScene());
  SimWorld& world = rig.world;
  SimCameras& cameras = rig.cameras;
  Scene bad = tableScene();
  bad.mutable_objects(1)->set_texture("opencv:no-such-image.png");
  try {
    cameras.loadScene(bad);
    FAIL() << "a missing texture was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("object 'can'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no-such-image.png"), std::string::npos) << e.what();
  }
  bad = tableScene();
  bad.mutable_objects(2)->set_color("green");
  EXPECT_THROW(cameras.loadScene(bad), Error);
  bad = tableScene();
  CameraSpec c = defaultCameras()[0];
  c.set_fx(-1);
  *bad.add_cameras() = c;
  EXPECT_THROW(cameras.loadScene(bad), Error);
  EXPECT_THROW(cameras.render("ceiling", world), Error);
  // The scene before the failures is still the one rendered.
  EXPECT_EQ(cameras.render("scene", world).object_index.at<int16_t>(0, 0), -1);
  const CameraFrame f = cameras.grab("scene", world, 1234);
  EXPECT_EQ(f.encoding(), "bgr8");
  EXPECT_EQ(f.data().size(), size_t(640 * 480 * 3));
  EXPECT_EQ(f.time_us(), 1234u);
}

TEST(SimCameras, EachFrameHasFreshNoise) {
  Rig rig(tableScene());
  SimWorld& world = rig.world;
  SimCameras& cameras = rig.cameras;
  const cv::Mat a = cameras.render("scene", world).bgr, b = cameras.render("scene", world).bgr;
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  EXPECT_GT(m[0], 0.5);  // sensor noise of sigma 2
  EXPECT_LT(m[0], 5.0);  // and nothing else moved
}

}  // namespace
}  // namespace apprentice::sim
