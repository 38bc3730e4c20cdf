// The simulated world: a UR5-like arm with a parallel-jaw gripper, a table and the objects of
// a Scene, advanced by Simbody one control period at a time (DESIGN.md "Time": lockstep with
// the firmware tick). Simbody stays behind this header (pimpl), so it can be included next to
// Eigen.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "proto/sim.pb.h"
#include "sim/robot/ur5_parameters.h"

namespace apprentice::sim {

/// A rigid pose in the robot base frame (z up): position (m), unit quaternion (w, x, y, z)
/// and the same rotation as a row-major 3x3 matrix (column k = body axis k in base frame).
struct RigidPose {
  double position_m[3];
  double quaternion[4];
  double rotation[3][3];
};

/// A solid of the robot as the cameras see it: a box (full extents) or a cylinder along its z
/// (size_m[0] = diameter, size_m[2] = length), centred at pose.
struct VisualPart {
  enum class Shape { kBox, kCylinder } shape = Shape::kBox;
  double size_m[3];
  RigidPose pose;
};

/// Integration and contact settings of a SimWorld.
struct SimWorldOptions {
  /// Simulated time one step() advances: the firmware's control period (us).
  uint32_t control_period_us = 1000;
  /// Fixed internal step of the semi-explicit Euler integrator (us); divides the period.
  uint32_t integrator_step_us = 250;
  /// Natural frequency every contact is tuned to (Hz): contact stiffness scales with the
  /// lighter body's mass so that k/m = (2 pi f)^2, well inside the integrator's stability
  /// bound (omega * step < 2).
  double contact_frequency_hz = 250.0;
  /// Damping ratio of the contact springs (normal and tangential).
  double contact_damping_ratio = 0.7;
};

/// Checks a scene as loadScene() would and throws apprentice::Error naming the object and
/// field at fault: unique non-empty names, positive finite sizes and masses, unit quaternions,
/// 0 or 6 initial joints inside the limits, objects not interpenetrating the table or each
/// other (more than 1 mm). Returns the scene with defaults filled in (table, friction,
/// normalized quaternions, home posture).
Scene validateScene(const Scene& scene);

/// The default scene: the default table (1.6 x 1.2 m top at z = 0, from x = -1.0 to 0.6) and
/// no objects; the robot at home.
Scene defaultScene();

/// The physical world. Not thread-safe; one owner drives step().
class SimWorld {
 public:
  explicit SimWorld(const SimWorldOptions& options = {});
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// Replaces the world by `scene` (validated, see validateScene) and resets the robot to its
  /// initial joints (home if none) at rest, commands to zero, and time to 0. A firmware that
  /// runs across scene loads needs a clock that adds the earlier worlds' time (SimClock alone
  /// goes back to 0 here). Throws apprentice::Error on
  /// a bad scene; the previous world is kept then.
  void loadScene(const Scene& scene);
  /// Reloads the current scene: objects back at their poses, robot at its initial joints.
  void reset();
  /// The scene loaded last (with defaults filled in).
  const Scene& scene() const;

  /// Joint torque commands (N m), held until the next call; saturated at the torque limits.
  /// A non-finite entry is taken as 0.
  void setJointTorques(const double torque_nm[ur5::kJoints]);
  /// Gripper actuator force (N), positive opens, negative squeezes; saturated at +-100 N.
  void setGripperForce(double force_n);
  /// Advances simulated time by exactly one control period. Throws apprentice::Error if
  /// Simbody fails or the state diverges (not expected for a validated scene).
  void step();

  /// Simulated time since the last loadScene (us).
  uint64_t time_us() const;
  /// The control period (us).
  uint32_t controlPeriod_us() const;
  /// Joint angles (rad) and speeds (rad/s).
  void jointPositions(double out_rad[ur5::kJoints]) const;
  void jointVelocities(double out_rad_s[ur5::kJoints]) const;
  /// Opening between the pads (m) and its rate (m/s, positive opening).
  double gripperWidth_m() const;
  double gripperVelocity_m_s() const;
  /// Squeeze force between the pads and the objects they touch (N, mean of the two pads'
  /// normal forces; 0 without contact).
  double gripperSqueezeForce_n() const;
  /// Ground-truth poses of all scene objects, in scene order.
  std::vector<ObjectPose> objectPoses() const;
  /// Ground-truth pose of the named object; throws apprentice::Error if there is none.
  RigidPose objectPose(const std::string& name) const;
  /// Moves the named object kinematically: its free mobilizer is set to `pose` (position and
  /// quaternion; the rotation matrix is not read) with the given velocities of its centre
  /// (m/s) and angular velocity (rad/s), both in the base frame. Physics takes over from
  /// there at the next step(), so a hand that holds an object sets it before every step. Throws
  /// apprentice::Error, changing nothing, for an unknown object, a non-finite value or a
  /// quaternion not of unit norm (tolerance 1e-3; it is normalized).
  void setObjectPose(const std::string& name, const RigidPose& pose, const double linear_m_s[3],
                     const double angular_rad_s[3]);
  /// Tool centre point now, from Simbody's kinematics.
  RigidPose toolPose() const;
  /// The arm's last link frame (the flange the gripper and the wrist camera are mounted on).
  RigidPose flangePose() const;
  /// The robot's solids where they are now, for the cameras: pedestal, the links as
  /// cylinders along their Denavit-Hartenberg offsets, the gripper's palm and its two jaws.
  std::vector<VisualPart> robotParts() const;
  /// Tool centre point at joint angles q (rad), from Simbody's kinematics.
  RigidPose toolPoseAt(const double q_rad[ur5::kJoints]) const;
  /// Joint torques (N m) that hold the arm and gripper still against gravity at q, from
  /// Simbody's own multibody model (no payload).
  void gravityTorques(const double q_rad[ur5::kJoints], double out_nm[ur5::kJoints]) const;
  /// Number of internal integrator steps taken since the last loadScene (for tests, benchmarks).
  uint64_t integratorSteps() const;

 private:
  struct Model;
  SimWorldOptions options_;
  std::unique_ptr<Model> model_;
};

}  // namespace apprentice::sim
