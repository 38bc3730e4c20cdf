// The navigation graph of section 6.2: nodes placed as the robot follows the person, edges
// where the robot moved between two nodes, door nodes where the person said a door was passed,
// and rooms, the parts of the graph that the door nodes separate, named by the person.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "host/mapping/pose2.h"

namespace apprentice::mapping {

/// One pose of the followed trajectory, with what the person said there.
struct TrajectorySample {
  Pose2 pose;              ///< the robot's pose, map frame
  bool door = false;       ///< the person marked "a door is passed here"
  std::string room_label;  ///< non-empty: the person named the room the robot is in here
};

/// How the graph is built from a trajectory.
struct GraphBuildParams {
  /// A new node is placed when the robot is this far from the node it is at ("when the robot
  /// has moved a certain distance", 6.2). Metres, > 0.
  double node_spacing_m = 1.0;
  /// Coming closer than this to an existing node (and closer than to the node the robot is
  /// at) means the robot is back there: it moves to that node, with an edge, and no new node is
  /// placed. This is how loops close. Keep it at least half a door's width, so that a pass
  /// through a known door reaches the door's node, and below the clearance the person keeps
  /// from walls, so that it never joins nodes on the two sides of a wall. Metres, in
  /// (0, node_spacing_m).
  double revisit_radius_m = 0.5;
};

/// A room label attached to a node: the person named the room while the robot was there.
struct RoomLabel {
  int node = -1;      ///< node index
  std::string label;  ///< e.g. "kitchen"
};

/// A room: a connected part of the graph once the door nodes are taken out.
struct Room {
  int id = -1;             ///< index in NavigationGraph::rooms()
  std::string label;       ///< the person's name for it; empty when it was never named
  std::vector<int> nodes;  ///< its nodes, ascending; never a door node
  std::vector<int> doors;  ///< door nodes with an edge into the room, ascending
};

/// Nodes and edges of the navigation graph, and after partitionRooms() its rooms. A door node
/// belongs to no room: it is the boundary between the rooms it joins (fig. 6.5).
class NavigationGraph {
 public:
  /// A node of the graph: a place the robot has been, in free space.
  struct Node {
    Pose2 pose;         ///< where the robot was when the node was placed, map frame
    bool door = false;  ///< a door or gateway node (6.5.2): in no room
  };
  /// An edge: the robot moved between these nodes, so it can again. Undirected, a < b.
  struct Edge {
    int a = -1;            ///< node index
    int b = -1;            ///< node index
    double length_m = 0;   ///< straight-line distance between the two nodes, metres
  };

  /// Builds the graph from the trajectory the robot followed (6.2) and partitions it into
  /// rooms with the labels the person gave on the way. A label given at a door node names the
  /// room the robot enters next. Throws Error on an empty trajectory, a non-finite pose, bad
  /// parameters, and on inconsistent labels (see partitionRooms).
  static NavigationGraph fromTrajectory(const std::vector<TrajectorySample>& trajectory,
                                        const GraphBuildParams& params = {});

  /// Adds a node; returns its index (nodes are numbered 0, 1, ... in the order added).
  /// Throws Error on a non-finite pose. Invalidates the rooms.
  int addNode(const Pose2& pose, bool door = false);
  /// Connects two nodes (a second call for the same pair does nothing). Throws Error on an
  /// unknown node or a == b. Invalidates the rooms.
  void addEdge(int a, int b);
  /// Marks or unmarks a node as a door node. Invalidates the rooms.
  void setDoor(int node, bool door);

  /// Splits the graph into rooms: connected components once door nodes are taken out; each
  /// room takes the label attached to one of its nodes. Throws Error naming the label and the
  /// nodes when a label is attached to a door node or an unknown node, when one label is given
  /// in two rooms (a door marked where there is none?), or when one room is given two labels
  /// (a door not marked?). Rooms are numbered by their lowest node.
  void partitionRooms(const std::vector<RoomLabel>& labels);

  /// Number of nodes.
  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  /// All nodes, by index.
  const std::vector<Node>& nodes() const { return nodes_; }
  /// One node; throws Error on an unknown index.
  const Node& node(int index) const;
  /// All edges, in the order added.
  const std::vector<Edge>& edges() const { return edges_; }
  /// The nodes joined to `index` by an edge, in the order the edges were added.
  const std::vector<int>& neighbours(int index) const;
  /// True when an edge joins a and b.
  bool hasEdge(int a, int b) const;
  /// The node nearest to a position, optionally ignoring door nodes; throws Error when there
  /// is no such node.
  int nearestNode(const Eigen::Vector2d& position_m, bool include_doors = true) const;

  /// True once partitionRooms() has run and nothing changed since.
  bool partitioned() const { return partitioned_; }
  /// The rooms; throws Error unless partitioned().
  const std::vector<Room>& rooms() const;
  /// The room with this label; throws Error naming it and the known labels when there is none.
  const Room& room(const std::string& label) const;
  /// The index of the room a node is in, or -1 for a door node. Throws Error unless
  /// partitioned() or on an unknown node.
  int roomOf(int node) const;
  /// The nodes of a room that are neither doors nor next to one: where the robot may stop
  /// to search, since stopping there blocks nobody's way (6.5.2). Throws Error on an unknown
  /// room.
  std::vector<int> nodesAwayFromDoors(int room) const;

 private:
  void checkNode(int index, const char* what) const;
  void requirePartitioned() const;

  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  std::vector<std::vector<int>> adjacency_;
  std::vector<Room> rooms_;
  std::vector<int> room_of_;  // per node; -1 for doors
  bool partitioned_ = false;
};

}  // namespace apprentice::mapping
