// The map of one home (section 6.4): the navigation graph with its doors and rooms, and the
// objects found in it, each with every detection (where the robot stood and the bearing it saw
// the object at) and, when seen from far enough apart, its triangulated position.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "host/mapping/navigation_graph.h"
#include "host/mapping/occupancy_grid.h"
#include "host/mapping/pose2.h"
#include "host/mapping/triangulation.h"

namespace apprentice::mapping {

/// One detection of an object: enough to look again from the same place (re-detection) and to
/// triangulate.
struct Detection {
  int node = -1;             ///< the graph node the robot searched from
  Pose2 robot_pose;          ///< the robot's pose at the detection, map frame
  double bearing_rad = 0;    ///< bearing to the object relative to the robot's heading, radians
  double time_s = 0;         ///< when, seconds since the map was started
};

/// An object in the map.
struct MapObject {
  std::string name;                      ///< the object's name in the vision database
  std::vector<Detection> detections;     ///< every detection, oldest first
  std::optional<Eigen::Vector2d> position_m;  ///< triangulated position, metres, when known
};

/// The map of a home.
struct HomeMap {
  std::string home_id;    ///< identifies the home: a map of another home is refused
  std::string home_name;  ///< for people, e.g. "flat, 3rd floor"
  NavigationGraph graph;  ///< partitioned into rooms
  std::vector<MapObject> objects;
  std::optional<OccupancyGrid> grid;  ///< the laser map from SLAM, to localize against
};

/// Throws Error unless `map` is the map of the home `home_id`: "map home.pb is of home 'a'
/// (flat), not of home 'b'". `where` names the map (a path) in the message.
void requireHome(const HomeMap& map, const std::string& home_id, const std::string& where);

/// The room an object is in: the room of the non-door node nearest to its triangulated
/// position when it has one, else the room of the node of its latest detection (or, for a
/// door node, of its nearest non-door neighbour). -1 when neither applies.
int roomOfObject(const HomeMap& map, const MapObject& object);

/// Indices into map.objects of the objects in the room with this label (objects are stored
/// area by area, 6.4). Throws Error on an unknown room label.
std::vector<int> objectsInRoom(const HomeMap& map, const std::string& room_label);

/// Triangulates an object from its detections (their rays from the robot poses) and, when the
/// rays fix a position, stores it; returns the triangulation either way.
Triangulation triangulateObject(MapObject& object, const TriangulationParams& params = {});

}  // namespace apprentice::mapping
