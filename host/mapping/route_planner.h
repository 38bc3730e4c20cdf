// Route planning on the navigation graph: A* with a Euclidean heuristic over a replaceable edge
// cost; Dijkstra is the case of a zero heuristic. Routes to a node or to a named room.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "host/mapping/navigation_graph.h"

namespace apprentice::mapping {

/// The cost of travelling an edge from node `from` to its neighbour `to`: >= 0, or +infinity
/// for an edge that may not be used (blocked). NaN or a negative cost is an Error.
using EdgeCost = std::function<double(const NavigationGraph& graph, int from, int to)>;

/// The default cost: the edge's length in metres.
double edgeLengthCost(const NavigationGraph& graph, int from, int to);

/// How to plan.
struct RouteOptions {
  /// Edge cost; empty means edgeLengthCost.
  EdgeCost cost;
  /// The heuristic is this times the straight-line distance to the goal. For A* to return the
  /// cheapest route it must not exceed the least cost per metre of any edge: 1 for the edge
  /// length (and for any cost that only adds to it). 0 makes the search Dijkstra's. Cost per
  /// metre, >= 0.
  double heuristic_cost_per_m = 1.0;
};

/// A planned route.
struct Route {
  std::vector<int> nodes;   ///< from the start node to the goal node, both included
  double cost = 0;          ///< sum of the edge costs along it
  double length_m = 0;      ///< sum of the edge lengths along it, metres
  int expanded = 0;         ///< nodes taken off the open list: the search's work
};

/// The cheapest route from `start` to `goal`. Throws Error on an unknown node, a bad cost or
/// option, and when no route exists ("no route from node 3 to node 9: ...").
Route planRoute(const NavigationGraph& graph, int start, int goal, const RouteOptions& options = {});

/// The cheapest route from `start` to any node of the room with this label (the room's nearest
/// node by route cost). Throws Error on an unknown room label and when no route exists.
Route planRouteToRoom(const NavigationGraph& graph, int start, const std::string& room_label,
                      const RouteOptions& options = {});

/// The cheapest route from `start` to any of `goals` (all valid nodes, at least one).
Route planRouteToAny(const NavigationGraph& graph, int start, const std::vector<int>& goals,
                     const RouteOptions& options = {});

}  // namespace apprentice::mapping
