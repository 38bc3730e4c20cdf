// Host-side control of the arm and gripper through the firmware link: each call sends one
// command, checks its acknowledgement and waits (on telemetry, i.e. firmware time) until the
// firmware reports the motion finished. Errors throw apprentice::Error with the firmware's
// reason.
#pragma once
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "host/link/link_client.h"

namespace apprentice::robot {

using Joints = std::array<double, 6>;

/// Tool-down orientation used for table-top grasps: tool z along -z of the base, jaws
/// (tool y) along `jaw_dir` (a horizontal direction).
Eigen::Matrix3d toolDown(const Eigen::Vector3d& jaw_dir);

/// Pose of a link Pose message, and back.
Eigen::Isometry3d toIsometry(const link::Pose& p);
link::Pose toLinkPose(const Eigen::Isometry3d& T);

struct MoveOptions {
  double speed_m_s = 0.0;        ///< Cartesian; 0 = firmware default
  double velocity_scale = 0.0;   ///< joint moves; 0 = firmware default
  double timeout_s = 60.0;       ///< wall time for the motion to finish
};

class Robot {
 public:
  /// Uses an open, handshaken client; asks for telemetry at telemetry_hz.
  explicit Robot(link::LinkClient& client, unsigned telemetry_hz = 100);

  void moveJoints(const Joints& q_rad, const MoveOptions& o = {});
  void moveTool(const Eigen::Isometry3d& pose, const MoveOptions& o = {});
  void openGripper(double timeout_s = 20.0);
  /// Closes until contact and squeezes; returns true if it closed on something.
  bool closeGripper(double force_n = 40.0, double timeout_s = 20.0);
  void gripperWidth(double width_m, double timeout_s = 20.0);
  /// Latest telemetry (waits for the first one).
  link::Telemetry telemetry(double timeout_s = 5.0);
  Eigen::Isometry3d toolPose() { return toIsometry(telemetry().tool()); }

  link::LinkClient& client() { return client_; }

 private:
  void waitMotion(uint32_t seq, double timeout_s, const std::string& what);
  void waitGripper(uint32_t seq, double timeout_s);
  uint32_t commandOk(const link::Envelope& env, const std::string& what);

  link::LinkClient& client_;
};

/// Name of a link::Result for messages ("RESULT_UNREACHABLE" -> "unreachable").
std::string resultName(link::Result r);

}  // namespace apprentice::robot
