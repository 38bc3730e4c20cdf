#include "host/mapping/navigation_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"

namespace apprentice::mapping {
namespace {

// A node counts as reached at its spacing up to rounding of the sampled trajectory.
constexpr double kSpacingTolerance = 1e-9;

void requireParams(const GraphBuildParams& p) {
  if (!(p.node_spacing_m > 0) || !std::isfinite(p.node_spacing_m)) {
    std::ostringstream msg;
    msg << "navigation graph: node_spacing_m must be > 0, got " << p.node_spacing_m;
    throw Error(msg.str());
  }
  if (!(p.revisit_radius_m > 0) || !(p.revisit_radius_m < p.node_spacing_m)) {
    std::ostringstream msg;
    msg << "navigation graph: revisit_radius_m must be in (0, node_spacing_m = "
        << p.node_spacing_m << "), got " << p.revisit_radius_m;
    throw Error(msg.str());
  }
}

}  // namespace

NavigationGraph NavigationGraph::fromTrajectory(const std::vector<TrajectorySample>& trajectory,
                                                const GraphBuildParams& params) {
  requireParams(params);
  if (trajectory.empty()) throw Error("navigation graph: the trajectory is empty");
  for (size_t i = 0; i < trajectory.size(); ++i) {
    requireFinite(trajectory[i].pose, "navigation graph: trajectory sample " + std::to_string(i));
    // A jump longer than the revisit radius could pass a known node (a door) unseen.
    if (i > 0) {
      const double step = distance_m(trajectory[i - 1].pose, trajectory[i].pose);
      if (step > params.revisit_radius_m) {
        std::ostringstream msg;
        msg << "navigation graph: trajectory samples " << i - 1 << " and " << i << " are " << step
            << " m apart, more than revisit_radius_m " << params.revisit_radius_m
            << ": sample the trajectory more densely";
        throw Error(msg.str());
      }
    }
  }

  NavigationGraph g;
  std::vector<RoomLabel> labels;
  std::vector<std::string> pending;  // labels given at a door node, for the next room node
  int current = -1;                  // the node the robot is at
  for (const TrajectorySample& s : trajectory) {
    if (current < 0) {
      current = g.addNode(s.pose, s.door);
    } else if (s.door) {
      // The same door passed again is its old node; a new door gets a node right here.
      int door = -1;
      double best = params.revisit_radius_m;
      for (int n = 0; n < g.nodeCount(); ++n) {
        const double d = distance_m(g.nodes_[n].pose, s.pose);
        if (g.nodes_[n].door && d < best) best = d, door = n;
      }
      if (door < 0) door = g.addNode(s.pose, true);
      if (door != current) g.addEdge(current, door);
      current = door;
    } else {
      // Back at a known place: the nearest node within the revisit radius that is nearer than
      // the node the robot is at (so it does not hop between two close nodes).
      int back = -1;
      double best = std::min(params.revisit_radius_m, distance_m(g.nodes_[current].pose, s.pose));
      for (int n = 0; n < g.nodeCount(); ++n) {
        const double d = distance_m(g.nodes_[n].pose, s.pose);
        if (n != current && d < best) best = d, back = n;
      }
      if (back >= 0) {
        g.addEdge(current, back);
        current = back;
      } else if (distance_m(g.nodes_[current].pose, s.pose) >=
                 params.node_spacing_m * (1 - kSpacingTolerance)) {
        const int n = g.addNode(s.pose);
        g.addEdge(current, n);
        current = n;
      }
    }
    if (!s.room_label.empty()) pending.push_back(s.room_label);
    if (!g.nodes_[current].door) {
      for (auto& l : pending) labels.push_back({current, std::move(l)});
      pending.clear();
    }
  }
  if (!pending.empty())
    throw Error("navigation graph: room label '" + pending.front() +
                "' was given at a door and the trajectory ends before entering a room");
  g.partitionRooms(labels);
  return g;
}

int NavigationGraph::addNode(const Pose2& pose, bool door) {
  requireFinite(pose, "navigation graph: node " + std::to_string(nodes_.size()));
  nodes_.push_back({pose, door});
  adjacency_.emplace_back();
  partitioned_ = false;
  return nodeCount() - 1;
}

void NavigationGraph::addEdge(int a, int b) {
  checkNode(a, "edge");
  checkNode(b, "edge");
  if (a == b) throw Error("navigation graph: an edge from node " + std::to_string(a) + " to itself");
  if (hasEdge(a, b)) return;
  edges_.push_back({std::min(a, b), std::max(a, b), distance_m(nodes_[a].pose, nodes_[b].pose)});
  adjacency_[a].push_back(b);
  adjacency_[b].push_back(a);
  partitioned_ = false;
}

void NavigationGraph::setDoor(int node, bool door) {
  checkNode(node, "setDoor");
  nodes_[node].door = door;
  partitioned_ = false;
}

void NavigationGraph::partitionRooms(const std::vector<RoomLabel>& labels) {
  for (const RoomLabel& l : labels) {
    if (l.node < 0 || l.node >= nodeCount())
      throw Error("navigation graph: room label '" + l.label + "' attached to node " +
                  std::to_string(l.node) + ", which does not exist");
    if (nodes_[l.node].door)
      throw Error("navigation graph: room label '" + l.label + "' attached to door node " +
                  std::to_string(l.node) + ": a door belongs to no room");
  }
  // Connected components of the graph without its door nodes, by depth-first search.
  std::vector<Room> rooms;
  std::vector<int> room_of(nodes_.size(), -1);
  for (int seed = 0; seed < nodeCount(); ++seed) {
    if (nodes_[seed].door || room_of[seed] >= 0) continue;
    Room r;
    r.id = static_cast<int>(rooms.size());
    std::vector<int> stack = {seed};
    room_of[seed] = r.id;
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      r.nodes.push_back(n);
      for (int m : adjacency_[n]) {
        if (nodes_[m].door) {
          r.doors.push_back(m);
        } else if (room_of[m] < 0) {
          room_of[m] = r.id;
          stack.push_back(m);
        }
      }
    }
    std::sort(r.nodes.begin(), r.nodes.end());
    std::sort(r.doors.begin(), r.doors.end());
    r.doors.erase(std::unique(r.doors.begin(), r.doors.end()), r.doors.end());
    rooms.push_back(std::move(r));
  }
  // Labels: the first node each room was named at, to report conflicts.
  std::vector<int> named_at(rooms.size(), -1);
  for (const RoomLabel& l : labels) {
    if (l.label.empty()) continue;
    Room& r = rooms[room_of[l.node]];
    if (!r.label.empty() && r.label != l.label) {
      std::ostringstream msg;
      msg << "navigation graph: one room was named '" << r.label << "' (at node "
          << named_at[r.id] << ") and '" << l.label << "' (at node " << l.node
          << "); is the door between them marked?";
      throw Error(msg.str());
    }
    for (const Room& other : rooms) {
      if (other.id != r.id && other.label == l.label) {
        std::ostringstream msg;
        msg << "navigation graph: room label '" << l.label << "' given in two rooms (at node "
            << named_at[other.id] << " and at node " << l.node
            << "); is a door marked between them where there is none?";
        throw Error(msg.str());
      }
    }
    if (r.label.empty()) {
      r.label = l.label;
      named_at[r.id] = l.node;
    }
  }
  rooms_ = std::move(rooms);
  room_of_ = std::move(room_of);
  partitioned_ = true;
}

const NavigationGraph::Node& NavigationGraph::node(int index) const {
  checkNode(index, "node");
  return nodes_[index];
}

const std::vector<int>& NavigationGraph::neighbours(int index) const {
  checkNode(index, "neighbours");
  return adjacency_[index];
}

bool NavigationGraph::hasEdge(int a, int b) const {
  if (a < 0 || a >= nodeCount()) return false;
  return std::find(adjacency_[a].begin(), adjacency_[a].end(), b) != adjacency_[a].end();
}

int NavigationGraph::nearestNode(const Eigen::Vector2d& position_m, bool include_doors) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int n = 0; n < nodeCount(); ++n) {
    if (!include_doors && nodes_[n].door) continue;
    const double d = (nodes_[n].pose.position_m() - position_m).norm();
    if (d < best_d) best_d = d, best = n;
  }
  if (best < 0)
    throw Error(include_doors ? "navigation graph: no node (the graph is empty)"
                              : "navigation graph: no node outside the doors");
  return best;
}

const std::vector<Room>& NavigationGraph::rooms() const {
  requirePartitioned();
  return rooms_;
}

const Room& NavigationGraph::room(const std::string& label) const {
  requirePartitioned();
  for (const Room& r : rooms_)
    if (!label.empty() && r.label == label) return r;
  std::string known;
  for (const Room& r : rooms_)
    if (!r.label.empty()) known += (known.empty() ? "" : ", ") + r.label;
  throw Error("unknown room '" + label + "' (the map's rooms: " + (known.empty() ? "none named" : known) +
              ")");
}

int NavigationGraph::roomOf(int node) const {
  requirePartitioned();
  checkNode(node, "roomOf");
  return room_of_[node];
}

std::vector<int> NavigationGraph::nodesAwayFromDoors(int room) const {
  requirePartitioned();
  if (room < 0 || room >= static_cast<int>(rooms_.size()))
    throw Error("navigation graph: no room " + std::to_string(room) + " (there are " +
                std::to_string(rooms_.size()) + ")");
  std::vector<int> out;
  for (int n : rooms_[room].nodes) {
    const auto& adj = adjacency_[n];
    if (std::none_of(adj.begin(), adj.end(), [&](int m) { return nodes_[m].door; })) out.push_back(n);
  }
  return out;
}

void NavigationGraph::checkNode(int index, const char* what) const {
  if (index < 0 || index >= nodeCount())
    throw Error(std::string("navigation graph: ") + what + ": no node " + std::to_string(index) +
                " (there are " + std::to_string(nodeCount()) + ")");
}

void NavigationGraph::requirePartitioned() const {
  if (!partitioned_)
    throw Error("navigation graph: rooms asked for before partitionRooms() (or after a change)");
}

}  // namespace apprentice::mapping
