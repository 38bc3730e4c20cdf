// The floor plan of a simulated home (thesis ch. 6): walls with thickness, door gaps between
// rooms, furniture as boxes and circles, and named rooms, read from a scene file
// (proto/home.proto, protobuf JSON) and checked when loaded. It answers the geometric questions
// the simulated base, laser and person ask: how far a ray goes, how far a point is from the
// nearest obstacle, which room a point is in.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "proto/home.pb.h"

namespace apprentice::sim::home {

/// A pose on the floor in the home frame (x, y metres; heading counter-clockwise, radians).
struct Pose2 {
  double x_m = 0;        ///< metres
  double y_m = 0;        ///< metres
  double theta_rad = 0;  ///< radians, counter-clockwise from the home's x axis
  /// The position part.
  Eigen::Vector2d position_m() const { return {x_m, y_m}; }
};

/// Wraps an angle to [-pi, pi].
double wrapToPi_rad(double angle_rad);

/// Radius the person keeps from walls and furniture along a route: a route leg closer than this
/// to an obstacle is refused ("through a wall"). Metres.
inline constexpr double kPersonClearance_m = 0.2;

/// The geometry of one home. A description (Simbody's sense): it never changes once loaded.
class FloorPlan {
 public:
  /// Builds and validates the plan. Throws Error naming the home, the field and the value at
  /// fault, e.g. "home 'flat': walls[3].thickness_m is 0 (must be > 0)".
  explicit FloorPlan(const apprentice::home::Home& description);

  /// The description it was built from.
  const apprentice::home::Home& description() const { return description_; }
  /// The home's id.
  const std::string& id() const { return description_.id(); }

  /// Distance along the ray from `origin_m` in direction `angle_rad` to the first wall or piece
  /// of furniture, or +infinity when nothing is hit within `max_range_m`. A ray starting inside
  /// an obstacle returns 0.
  double castRay_m(const Eigen::Vector2d& origin_m, double angle_rad, double max_range_m) const;

  /// Distance from a point to the nearest wall or furniture surface; 0 inside one. Metres.
  double clearance_m(const Eigen::Vector2d& point_m) const;
  /// What the nearest obstacle to a point is, for messages: "wall 3", "furniture 'sofa'".
  std::string nearestObstacle(const Eigen::Vector2d& point_m) const;

  /// The name of the room a point lies in, or "" outside every room.
  std::string roomAt(const Eigen::Vector2d& point_m) const;
  /// The room names, in file order.
  std::vector<std::string> roomNames() const;
  /// The route with this name; throws Error naming it and the known routes when there is none.
  const apprentice::home::Route& route(const std::string& name) const;

 private:
  struct Polygon {  // convex, counter-clockwise corners
    std::vector<Eigen::Vector2d> corners;
    std::string what;
  };
  struct Disc {
    Eigen::Vector2d center;
    double radius_m;
    std::string what;
  };
  void validate() const;

  apprentice::home::Home description_;
  std::vector<Polygon> polygons_;
  std::vector<Disc> discs_;
  std::vector<std::vector<Eigen::Vector2d>> room_outlines_;
};

/// Reads a home scene file (protobuf JSON, unknown fields refused) and validates it; errors are
/// prefixed by the path.
FloorPlan loadHome(const std::string& path);

}  // namespace apprentice::sim::home
