// The UR5-like arm and its parallel-jaw gripper: the one description both the simulator and the
// firmware model are built from (they must agree; tests compare them). Plain constants, no
// dependencies, so any target may include it.
#pragma once

namespace apprentice::sim::ur5 {

constexpr int kJoints = 6;
constexpr double kPi = 3.14159265358979323846;

/// Standard Denavit-Hartenberg parameters; link frame i = frame i-1 * Rz(theta_i) Tz(d_i)
/// Tx(a_i) Rx(alpha_i), theta_i = joint angle i. Base frame: z up, table top at z = 0.
constexpr double kDhA_m[kJoints] = {0.0, -0.425, -0.39225, 0.0, 0.0, 0.0};
constexpr double kDhD_m[kJoints] = {0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823};
constexpr double kDhAlpha_rad[kJoints] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};

/// Link masses (kg) and centres of mass in each DH link frame (m).
constexpr double kLinkMass_kg[kJoints] = {3.7, 8.393, 2.275, 1.219, 1.219, 0.1879};
constexpr double kLinkCom_m[kJoints][3] = {{0, -0.02561, 0.00193}, {0.2125, 0, 0.11336},
                                           {0.15, 0, 0.0265},      {0, -0.0018, 0.01634},
                                           {0, 0.0018, 0.01634},   {0, 0, -0.001159}};

/// Link inertias: each link is a solid cylinder of radius kLinkRadius_m and length
/// kLinkLength_m[i] about its centre of mass, its axis along the link frame axis
/// kLinkAxis[i] (0 = x, 1 = y, 2 = z): the shoulder housing along y1 (the base z axis), the
/// upper arm and forearm along x (their DH a), the wrists along z (their DH d), the flange disc.
constexpr double kLinkRadius_m = 0.06;
constexpr double kLinkLength_m[kJoints] = {0.15, 0.425, 0.39225, 0.12, 0.12, 0.04};
constexpr int kLinkAxis[kJoints] = {1, 0, 0, 2, 2, 2};

/// Principal moment (kg m^2) of link i about its centre of mass along link-frame axis k:
/// solid cylinder, m r^2 / 2 about its axis, m (3 r^2 + L^2) / 12 across it.
constexpr double linkInertia(int i, int k) {
  return k == kLinkAxis[i]
             ? kLinkMass_kg[i] * kLinkRadius_m * kLinkRadius_m / 2.0
             : kLinkMass_kg[i] * (3.0 * kLinkRadius_m * kLinkRadius_m +
                                  kLinkLength_m[i] * kLinkLength_m[i]) / 12.0;
}

/// Joint limits: position +-2 pi except the elbow (joint 3) +-pi; speed; torque.
constexpr double kPositionMax_rad[kJoints] = {2 * kPi, 2 * kPi, kPi, 2 * kPi, 2 * kPi, 2 * kPi};
constexpr double kVelocityMax_rad_s = 3.15;
constexpr double kTorqueMax_nm[kJoints] = {150, 150, 150, 28, 28, 28};
/// Viscous joint friction (N m s / rad).
constexpr double kJointDamping_nms_rad[kJoints] = {2.0, 2.0, 2.0, 0.5, 0.5, 0.5};

/// Home posture: tool pointing straight down above the table; TCP at (-0.487, -0.109, 0.282).
constexpr double kHome_rad[kJoints] = {0, -1.571, 1.571, -1.571, -1.571, 0};

// ---- gripper, in the flange (link 6) frame -------------------------------------------------
/// Gripper body (palm, actuator) mass and centre of mass.
constexpr double kGripperMass_kg = 0.9;
constexpr double kGripperCom_m[3] = {0, 0, 0.06};
/// Palm modelled as a solid brick of these full extents for its inertia.
constexpr double kGripperBoxSize_m[3] = {0.08, 0.14, 0.12};
/// Each jaw (finger + pad) slides along the flange y axis; its mass sits at the pad centre
/// (0, +-(width/2 + kPadThickness_m/2), kPadCenterZ_m). The two jaws are symmetric, so for a
/// gravity model they add 2 kJawMass_kg at (0, 0, kPadCenterZ_m) whatever the opening.
constexpr double kJawMass_kg = 0.1;
/// Opening between the pads (m) and the actuator's squeeze force limit (N).
constexpr double kWidthMin_m = 0.0;
constexpr double kWidthMax_m = 0.085;
constexpr double kGripForceMax_n = 100.0;
/// Viscous friction of each jaw's slide (N s / m).
constexpr double kJawDamping_ns_m = 200.0;
/// Pads: kPadWidth_m along flange x, kPadLength_m along flange z, centred at kPadCenterZ_m.
constexpr double kPadWidth_m = 0.02;
constexpr double kPadLength_m = 0.04;
constexpr double kPadThickness_m = 0.01;
constexpr double kPadCenterZ_m = 0.15;
/// Coulomb friction coefficient of the pads' rubber.
constexpr double kPadFriction = 1.0;
/// Tool centre point: the flange frame moved this far along its z, same orientation.
constexpr double kTcpOffsetZ_m = 0.15;

}  // namespace apprentice::sim::ur5
