#include "host/teleop/path_camera.h"

#include <algorithm>

#include <Eigen/Geometry>

#include "common/error.h"
#include "host/robot/demo.h"

namespace apprentice::teleop {

namespace {

struct View {
  Eigen::Vector3d eye, target;
};

View viewOf(const std::vector<Eigen::Vector3d>& path) {
  if (path.size() < 2) throw Error("a path to watch needs at least two points");
  Eigen::Vector3d lo = path.front(), hi = path.front();
  for (const auto& p : path) {
    if (!p.allFinite()) throw Error("a path to watch has a point that is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d target = 0.5 * (lo + hi);
  return {target + Eigen::Vector3d(0, -0.70, 0.85), target};
}

/// Where the camera's optical axis meets the table top (z = 0).
Eigen::Vector3d axisOnTable(const View& v) {
  const Eigen::Vector3d d = v.target - v.eye;
  return v.eye + (v.eye.z() / -d.z()) * d;
}

}  // namespace

sim::CameraSpec cameraOverPath(const std::vector<Eigen::Vector3d>& path_m) {
  const View v = viewOf(path_m);
  // OpenCV's camera frame: z forward, x right, y down.
  const Eigen::Vector3d z = (v.target - v.eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  const Eigen::Quaterniond q(R);
  sim::CameraSpec c;
  c.set_name("scene");
  c.set_width(640);
  c.set_height(480);
  c.set_fx(800);
  c.set_fy(800);
  c.set_cx(320);
  c.set_cy(240);
  auto* p = c.mutable_pose();
  p->mutable_position_m()->set_x(v.eye.x());
  p->mutable_position_m()->set_y(v.eye.y());
  p->mutable_position_m()->set_z(v.eye.z());
  p->set_qw(q.w());
  p->set_qx(q.x());
  p->set_qy(q.y());
  p->set_qz(q.z());
  return c;
}

robot::CameraSetupOptions calibrationForPath(const std::vector<Eigen::Vector3d>& path_m) {
  robot::CameraSetupOptions o;
  const Eigen::Vector3d spot = axisOnTable(viewOf(path_m));
  // The board's origin corner, so that its printed squares are centred on the spot.
  o.board_x_m = spot.x() - 0.5 * (o.board.cols + 1) * o.board.square_m;
  o.board_y_m = spot.y() - 0.5 * (o.board.rows + 1) * o.board.square_m;
  o.board_theta_rad = 0;
  return o;
}

sim::Scene sceneForPath(sim::Scene scene, const std::vector<Eigen::Vector3d>& path_m) {
  const View v = viewOf(path_m);
  scene.clear_cameras();
  *scene.add_cameras() = cameraOverPath(path_m);
  // The table under the path and the board's spot, 0.1 m to spare.
  Eigen::Vector2d lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
  std::vector<Eigen::Vector3d> cover = path_m;
  const Eigen::Vector3d spot = axisOnTable(v);
  cover.push_back(spot + Eigen::Vector3d(0.2, 0.15, 0));
  cover.push_back(spot - Eigen::Vector3d(0.2, 0.15, 0));
  for (const auto& p : cover) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  lo -= Eigen::Vector2d::Constant(0.1);
  hi += Eigen::Vector2d::Constant(0.1);
  sim::Table* t = scene.mutable_table();
  const Eigen::Vector2d c(t->center_m().x(), t->center_m().y()), half(0.5 * t->size_m().x(), 0.5 * t->size_m().y());
  const Eigen::Vector2d new_lo = lo.cwiseMin(c - half), new_hi = hi.cwiseMax(c + half);
  t->mutable_center_m()->set_x(0.5 * (new_lo.x() + new_hi.x()));
  t->mutable_center_m()->set_y(0.5 * (new_lo.y() + new_hi.y()));
  t->mutable_size_m()->set_x(new_hi.x() - new_lo.x());
  t->mutable_size_m()->set_y(new_hi.y() - new_lo.y());
  if (scene.initial_joints_rad_size() == 0)
    for (double q : robot::homeJoints()) scene.add_initial_joints_rad(q);
  return scene;
}

}  // namespace apprentice::teleop
