// Trajectories for the mapping tests: a person walked along polylines, sampled densely, with
// door marks and room names at given corners.
#pragma once
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "host/mapping/navigation_graph.h"

namespace apprentice::mapping::walks {

/// A corner of a walk and what the person says on reaching it.
struct Waypoint {
  Waypoint(double x, double y, bool door_here = false, std::string label = {})
      : x_m(x), y_m(y), door(door_here), room_label(std::move(label)) {}
  double x_m;
  double y_m;
  bool door;
  std::string room_label;
};

/// Samples the polyline through the waypoints every step_m (heading along the segment); the
/// door mark and room label of a waypoint go on the sample at that waypoint.
inline std::vector<TrajectorySample> walk(const std::vector<Waypoint>& points, double step_m = 0.05) {
  std::vector<TrajectorySample> out;
  for (size_t i = 0; i < points.size(); ++i) {
    const Waypoint& p = points[i];
    if (i > 0) {
      const Waypoint& q = points[i - 1];
      const double len = std::hypot(p.x_m - q.x_m, p.y_m - q.y_m);
      const double heading = std::atan2(p.y_m - q.y_m, p.x_m - q.x_m);
      const int steps = static_cast<int>(std::ceil(len / step_m));
      for (int k = 1; k < steps; ++k) {
        const double t = static_cast<double>(k) / steps;
        TrajectorySample s;
        s.pose = {q.x_m + t * (p.x_m - q.x_m), q.y_m + t * (p.y_m - q.y_m), heading};
        out.push_back(s);
      }
    }
    TrajectorySample s;
    s.pose = {p.x_m, p.y_m, out.empty() ? 0.0 : out.back().pose.theta_rad};
    s.door = p.door;
    s.room_label = p.room_label;
    out.push_back(s);
  }
  return out;
}

/// Three rooms in a row along y = 1: "kitchen" x in [0, 4], door at x = 4, "hall" x in [4, 8],
/// door at x = 8, "study" x in [8, 12]. The person names each room in its middle.
inline std::vector<Waypoint> threeRoomsInARow() {
  return {{0.5, 1, false, ""}, {2, 1, false, "kitchen"}, {4, 1, true, ""},
          {6, 1, false, "hall"}, {8, 1, true, ""}, {10, 1, false, "study"}, {11.5, 1}};
}

}  // namespace apprentice::mapping::walks
