// The host's own forward kinematics of the arm: where the flange (the arm's last link, which
// carries the gripper and the wrist camera) is for the joint angles the firmware reports. The
// host reads the arm only through the link, so what needs the flange pose (hand-eye
// calibration, a camera on the wrist) computes it here from the telemetry's joints, from the
// same UR5-like numbers the firmware's and the simulator's models are written from.
#pragma once
#include <Eigen/Geometry>

#include "host/link/link_client.h"
#include "host/robot/robot.h"

namespace apprentice::robot {

/// Tool centre point in the flange frame: along the flange z axis, same orientation (m).
constexpr double kTcpOffsetZ_m = 0.15;

/// base_from_flange for joint angles q (rad): standard Denavit-Hartenberg, link frame i =
/// frame i-1 * Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i), base z up.
Eigen::Isometry3d flangePose(const Joints& q_rad);
/// The TCP of that flange pose, and the flange of a TCP pose.
Eigen::Isometry3d tcpOfFlange(const Eigen::Isometry3d& base_from_flange);
Eigen::Isometry3d flangeOfTcp(const Eigen::Isometry3d& base_from_tcp);

/// The joint angles of a telemetry sample. Throws apprentice::Error unless it has six.
Joints jointsOf(const link::Telemetry& t);

/// Waits until the arm is still (every joint slower than max_rad_s in telemetry) and returns
/// that sample: a view taken for calibration or a look must not be paired with joints read
/// while the servo still settles. Throws apprentice::Error after timeout_s of wall time.
link::Telemetry waitStill(link::LinkClient& link, double max_rad_s = 2e-3, double timeout_s = 10.0);

}  // namespace apprentice::robot
