#include "host/robot/arm_kinematics.h"

#include <cmath>

#include "common/error.h"

namespace apprentice::robot {
namespace {

struct DhRow {
  double a_m, d_m, alpha_rad;
};
// UR5 (sim/robot/ur5_parameters.h and firmware/core/arm_model.cc hold the same numbers).
constexpr DhRow kDh[6] = {{0.0, 0.089159, M_PI / 2}, {-0.425, 0.0, 0.0},       {-0.39225, 0.0, 0.0},
                          {0.0, 0.10915, M_PI / 2},  {0.0, 0.09465, -M_PI / 2}, {0.0, 0.0823, 0.0}};

}  // namespace

Eigen::Isometry3d flangePose(const Joints& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    const DhRow& r = kDh[i];
    T = T * Eigen::AngleAxisd(q[size_t(i)], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(r.a_m, 0, r.d_m) *
        Eigen::AngleAxisd(r.alpha_rad, Eigen::Vector3d::UnitX());
  }
  return T;
}

Eigen::Isometry3d tcpOfFlange(const Eigen::Isometry3d& X) { return X * Eigen::Translation3d(0, 0, kTcpOffsetZ_m); }
Eigen::Isometry3d flangeOfTcp(const Eigen::Isometry3d& X) { return X * Eigen::Translation3d(0, 0, -kTcpOffsetZ_m); }

Joints jointsOf(const link::Telemetry& t) {
  if (t.position_rad_size() != 6)
    throw Error("telemetry has " + std::to_string(t.position_rad_size()) + " joint positions, not 6");
  Joints q;
  for (int i = 0; i < 6; ++i) q[size_t(i)] = t.position_rad(i);
  return q;
}

link::Telemetry waitStill(link::LinkClient& link, double max_rad_s, double timeout_s) {
  return link.waitTelemetry(
      [max_rad_s](const link::Telemetry& t) {
        if (t.velocity_rad_s_size() != 6) return false;
        for (float v : t.velocity_rad_s())
          if (std::abs(v) > max_rad_s) return false;
        return true;
      },
      timeout_s, "the arm to stand still");
}

}  // namespace apprentice::robot
