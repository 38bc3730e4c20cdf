// Kinematic models (forward kinematics and joint limits, no dynamics) of the three robot hands
// of the grasp mapping study (thesis 4.1.3, fig. 4.4): the Barrett hand, the DLR hand and the
// Robonaut hand, and the fit of a hand's fingertips to target points by least squares.
//
// Every finger is a planar chain of up to four links that curls in its own plane, optionally
// turned about an axis first (a Barrett spread or a finger's abduction). Link lengths, joint
// couplings and joint limits come from the hands' literature and from the GraspIt! models the
// thesis used; docs/grasp_mapping_net.md lists them and their sources.
//
// Frames: each hand's palm frame is described with its factory; in all three z is the back of
// the hand and the fingers close on the -z side (DLR and Robonaut: x distal, y towards the
// thumb). Lengths in metres, angles in radians.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace apprentice::grasp {

/// One independent joint variable (a motor, possibly driving coupled joints) of a robot hand.
struct HandDof {
  std::string name;
  double min_rad = 0, max_rad = 0;  ///< the joint limits of the hand
  /// The range the grasp mapping may use, inside the joint limits: narrower for the spread and
  /// abduction joints, so that fingers cannot lock each other (figs. 4.7, 4.8).
  double mapping_min_rad = 0, mapping_max_rad = 0;
  /// Held at fixed_rad by the mapping (the Barrett spread, 4.1.3.1): not a network output.
  bool mapping_fixed = false;
  double fixed_rad = 0;
  /// The joint value of the hand's open posture and of its closed posture (used by the
  /// human-to-robot finger correspondence).
  double open_rad = 0, closed_rad = 0;
};

/// One link of a finger's planar chain: it turns by ratio * q[dof] + offset_rad relative to
/// the previous link (dof -1: the fixed offset only).
struct FingerLink {
  double length_m = 0;
  int dof = -1;
  double ratio = 1;
  double offset_rad = 0;
};

/// A finger: a planar chain from base_m along `extension` that curls away from `dorsal`
/// (towards -dorsal), after a turn of turn_sign * q[turn_dof] about `dorsal` through turn_pivot_m.
struct RobotFinger {
  std::string name;
  Eigen::Vector3d base_m = Eigen::Vector3d::Zero();    ///< the first link's joint, unturned
  Eigen::Vector3d extension = Eigen::Vector3d::UnitX(); ///< unit: the straight finger's direction
  Eigen::Vector3d dorsal = -Eigen::Vector3d::UnitZ();   ///< unit, perpendicular to extension
  int turn_dof = -1;                                    ///< spread / abduction, -1: none
  double turn_sign = 1;
  Eigen::Vector3d turn_pivot_m = Eigen::Vector3d::Zero();
  std::vector<FingerLink> links;
};

/// A robot hand: its joint variables and its fingers.
struct RobotHandModel {
  std::string name;        ///< "barrett", "dlr", "robonaut"
  std::vector<HandDof> dofs;
  std::vector<RobotFinger> fingers;

  /// Number of joint variables.
  int dofCount() const { return static_cast<int>(dofs.size()); }
  /// The fingertip (end of the last link) of finger f for joint values q (dofCount() entries).
  Eigen::Vector3d fingertip(int f, const Eigen::VectorXd& q) const;
  /// The start and end of every link of finger f (links + 1 points).
  std::vector<Eigen::Vector3d> linkPoints(int f, const Eigen::VectorXd& q) const;
  /// The index of finger `name`; throws Error if the hand has none.
  int finger(const std::string& name) const;
  /// The joint values of the open and closed postures (HandDof::open_rad, closed_rad).
  Eigen::VectorXd openPosture() const;
  Eigen::VectorXd closedPosture() const;
  /// The indices of the dofs the mapping drives (all but the mapping_fixed ones), in order.
  std::vector<int> mappedDofs() const;
};

/// The Barrett hand BH8 (4 DoF: one spread for fingers 1 and 2, one closing joint per finger
/// with the distal link coupled at 1/3).
RobotHandModel barrettHand();
/// The DLR hand II (four identical 3-DoF fingers: abduction, proximal flexion, medial flexion
/// with the distal joint coupled to it; 12 DoF).
RobotHandModel dlrHand();
/// The NASA Robonaut hand (14 DoF as in GraspIt!: thumb 3, index 3, middle 3, a palm joint
/// cupping ring and little, ring 2, little 2).
RobotHandModel robonautHand();
/// "barrett", "dlr" or "robonaut"; throws Error naming the unknown hand and the known ones.
RobotHandModel robotHand(const std::string& name);
/// The known hand names.
const std::vector<std::string>& robotHandNames();

/// A target for one finger's fingertip.
struct FingertipTarget {
  int finger = 0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

/// The joint values, inside the mapping ranges (mapping_fixed dofs at fixed_rad), that bring
/// the targeted fingertips closest to their targets in the least-squares sense: a bounded
/// Gauss-Newton (Levenberg-Marquardt) fit from `start` (joints at a bound that the descent
/// would push out are held for the step), with a pull towards `start` (3 mm per radian on
/// flexions, 20 mm per radian on spread and abduction joints) that makes redundant fits unique
/// and smooth. Returns the joint values (dofCount() entries).
Eigen::VectorXd fitFingertips(const RobotHandModel& hand, const std::vector<FingertipTarget>& targets,
                              const Eigen::VectorXd& start);

/// The smallest distance between any link of finger a and any link of finger b (segments).
double fingerDistance(const RobotHandModel& hand, int a, int b, const Eigen::VectorXd& q);

}  // namespace apprentice::grasp
