// The simulator's poses (scene Pose3, SimWorld's RigidPose) as Eigen isometries and back, for
// the simulator's own code (the host has its own: it may not include sim/).
#pragma once
#include <Eigen/Geometry>

#include "proto/sim.pb.h"
#include "sim/robot/sim_world.h"

namespace apprentice::sim {

inline Eigen::Isometry3d isometryOf(const Pose3& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(p.qw(), p.qx(), p.qy(), p.qz()).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position_m().x(), p.position_m().y(), p.position_m().z());
  return X;
}

inline Eigen::Isometry3d isometryOf(const RigidPose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = p.position_m[r];
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = p.rotation[r][c];
  }
  return X;
}

/// A scene pose (quaternion with w >= 0).
inline Pose3 poseOf(const Eigen::Isometry3d& X) {
  Pose3 p;
  Eigen::Quaterniond q(X.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  p.mutable_position_m()->set_x(X.translation().x());
  p.mutable_position_m()->set_y(X.translation().y());
  p.mutable_position_m()->set_z(X.translation().z());
  p.set_qw(q.w());
  p.set_qx(q.x());
  p.set_qy(q.y());
  p.set_qz(q.z());
  return p;
}

/// A RigidPose (rotation orthonormalized into a unit quaternion).
inline RigidPose rigidPoseOf(const Eigen::Isometry3d& pose) {
  RigidPose p{};
  const Eigen::Quaterniond u = Eigen::Quaterniond(pose.linear()).normalized();
  const Eigen::Matrix3d r = u.toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    p.position_m[i] = pose.translation()(i);
    for (int j = 0; j < 3; ++j) p.rotation[i][j] = r(i, j);
  }
  p.quaternion[0] = u.w();
  p.quaternion[1] = u.x();
  p.quaternion[2] = u.y();
  p.quaternion[3] = u.z();
  return p;
}

}  // namespace apprentice::sim
