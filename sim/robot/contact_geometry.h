// Point-in-solid queries of the simulator's contact model: how deep a point lies inside a
// box or a cylinder and which way it would be pushed out. Internal to sim/robot (uses Simbody
// types; do not include next to Eigen with a file-scope `using namespace SimTK`).
#pragma once
#include <vector>

#include <SimTKcommon.h>

namespace apprentice::sim {

/// A convex solid in its own frame, centred at the origin.
struct Solid {
  enum class Kind { kBox, kCylinder };
  Kind kind = Kind::kBox;
  /// Box: half extents along x, y, z. Cylinder: [0] = radius, [2] = half height (axis z).
  SimTK::Vec3 half_m{0.0};
  /// Radius of a sphere around the origin that holds the solid.
  double boundingRadius_m() const;
};

/// Result of a penetration query.
struct Penetration {
  bool inside = false;
  double depth_m = 0.0;       ///< distance to the nearest surface (> 0 when inside)
  SimTK::UnitVec3 normal;     ///< outward surface normal there, in the query's frame
};

/// Where point p (in the solid's frame) lies relative to the solid.
Penetration penetrate(const Solid& solid, const SimTK::Vec3& p);

/// Probe points on a body's surface (in its frame) used to detect its contacts: box corners
/// and edge midpoints; cylinder rims (n around each) and cap centres.
std::vector<SimTK::Vec3> surfaceProbes(const Solid& solid, int cylinder_segments);

/// Denser surface samples for load-time overlap checks (a grid on every face).
std::vector<SimTK::Vec3> surfaceSamples(const Solid& solid, int per_edge);

}  // namespace apprentice::sim
