#include "host/mapping/home_map.h"

#include <limits>

#include "common/error.h"

namespace apprentice::mapping {

void requireHome(const HomeMap& map, const std::string& home_id, const std::string& where) {
  if (map.home_id == home_id) return;
  std::string of = "'" + map.home_id + "'";
  if (!map.home_name.empty()) of += " (" + map.home_name + ")";
  throw Error("map " + where + " is of home " + of + ", not of home '" + home_id + "'");
}

int roomOfObject(const HomeMap& map, const MapObject& object) {
  const NavigationGraph& g = map.graph;
  if (object.position_m) {
    if (g.nodeCount() == 0) return -1;
    bool any_room_node = false;
    for (const auto& n : g.nodes()) any_room_node |= !n.door;
    if (any_room_node) return g.roomOf(g.nearestNode(*object.position_m, false));
  }
  if (object.detections.empty()) return -1;
  const int node = object.detections.back().node;
  if (const int room = g.roomOf(node); room >= 0) return room;
  // Seen from a door: the room of the nearest neighbour that is in one.
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int m : g.neighbours(node)) {
    const double d = distance_m(g.node(m).pose, g.node(node).pose);
    if (!g.node(m).door && d < best_d) best_d = d, best = m;
  }
  return best < 0 ? -1 : g.roomOf(best);
}

std::vector<int> objectsInRoom(const HomeMap& map, const std::string& room_label) {
  const int room = map.graph.room(room_label).id;
  std::vector<int> out;
  for (size_t i = 0; i < map.objects.size(); ++i)
    if (roomOfObject(map, map.objects[i]) == room) out.push_back(static_cast<int>(i));
  return out;
}

Triangulation triangulateObject(MapObject& object, const TriangulationParams& params) {
  std::vector<BearingRay> rays;
  for (const Detection& d : object.detections) rays.push_back(rayOfDetection(d.robot_pose, d.bearing_rad));
  Triangulation t = triangulate(rays, params);
  if (t.valid) object.position_m = t.position_m;
  return t;
}

}  // namespace apprentice::mapping
