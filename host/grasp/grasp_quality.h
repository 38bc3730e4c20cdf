// Grasp quality measures (thesis 4.4.4.1, after GraspIt!, Miller and Allen 1999): the 6-D
// grasp wrench space spanned by the forces and torques a grasp's contacts can apply, its
// epsilon-L1 (the smallest maximum wrench the grasp can resist, for power grasps) and its
// volume-L1 (for precision grasps).
//
// Each contact is a point contact with Coulomb friction mu. Its friction cone is linearized
// with E edges, each a force of unit normal component,
//   f_k = n + mu (cos a_k t1 + sin a_k t2),  a_k = 2 pi k / E,  k = 0 .. E-1,
// with n the unit inward normal and (t1, t2) a right-handed tangent basis. The wrench of an
// edge is w_k = (f_k, (p - c) x f_k / r): the torque about the object's centre c divided by
// the object's largest radius r, so forces and torques are comparable and the measure does
// not depend on the object's scale. The grasp wrench space is the convex hull of the union of
// all contacts' edge wrenches (the L1 hull: a unit sum of normal forces). epsilon-L1 is the
// distance from the origin to the nearest facet of the hull when the origin lies strictly
// inside it (force closure), else 0; volume-L1 is the hull's 6-D volume.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proto/grasp.pb.h"

namespace apprentice::grasp {

/// A point contact with friction between a finger and the object.
struct PointContact {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< where it touches (m), object frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();     ///< surface normal into the object; any
                                                         ///< non-zero length (normalized)
  /// The direction of the friction cone's first edge in the tangent plane (the part of it
  /// orthogonal to the normal is used). Unset: chosen from the normal alone
  /// (firstConeEdgeTangent). Only the linearization's phase depends on it.
  std::optional<Eigen::Vector3d> tangent;
};

/// A grasp to evaluate: its contacts on one object and the object's size.
struct GraspContacts {
  std::vector<PointContact> contacts;                  ///< at least one
  double torque_radius_m = 0;                          ///< r: the object's largest radius (m), > 0
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  ///< c: torques are taken about it (m)
};

/// The linearized friction cone every contact gets.
struct FrictionCone {
  /// mu, Coulomb friction between finger and object (>= 0). The thesis names no value; 0.5
  /// is the middle of the reference grasp's three (docs/grasp_quality.md).
  double friction_coefficient = 0.5;
  /// E, edges per cone (>= 3). The thesis names no value; 8, as in the reference grasp.
  int edges = 8;
};

/// The grasp's quality measures.
struct GraspQuality {
  bool force_closure = false;      ///< the origin strictly inside the grasp wrench space
  double epsilon_l1 = 0;           ///< distance from the origin to the nearest facet; 0 without
                                   ///< force closure (dimensionless: a unit sum of normal forces)
  double volume_l1 = 0;            ///< the grasp wrench space's 6-D volume; 0 when it is flat
  int wrench_space_dimension = 0;  ///< dimension of the edge wrenches' affine hull (0 .. 6)
};

/// The unit direction t1 of a contact's first cone edge in its tangent plane: the contact's
/// tangent made orthogonal to the normal when it has one, else normal x e with e the
/// coordinate axis least aligned with the normal (the first such axis on a tie).
Eigen::Vector3d firstConeEdgeTangent(const PointContact& contact);

/// The edge wrenches of every contact, contact by contact, edge k of contact i in column
/// i * E + k: forces (rows 0-2) and torques divided by r (rows 3-5). Throws Error on bad
/// contacts or cone settings (see graspQuality).
Eigen::Matrix<double, 6, Eigen::Dynamic> edgeWrenches(const GraspContacts& grasp, const FrictionCone& cone);

/// epsilon-L1 and volume-L1 of the grasp. Degenerate grasps (one contact, two antipodal
/// contacts, frictionless coplanar contacts: edge wrenches spanning fewer than 6 dimensions)
/// are not force closure with epsilon and volume 0. Throws Error naming the field at fault for
/// no contacts, a zero or non-finite position, normal or tangent, a tangent along the normal,
/// r <= 0 or non-finite, mu < 0 or non-finite, or fewer than 3 edges.
GraspQuality graspQuality(const GraspContacts& grasp, const FrictionCone& cone);

/// The grasp of a contacts file's message, validated as graspQuality does; errors start with
/// `where` (the file's path).
GraspContacts graspContactsFromFile(const GraspContactsFile& file, const std::string& where);

/// Reads a contacts file (GraspContactsFile as JSON: {"torque_radius_m": r, "contacts":
/// [{"position_m": [x, y, z], "normal": [nx, ny, nz]}, ...], "center_m": [x, y, z]}, centre
/// optional) and validates it. Throws Error naming the path, and the key at fault, for a
/// missing file, bad JSON, an unknown key or a bad value.
GraspContacts readGraspContacts(const std::string& path);

}  // namespace apprentice::grasp
