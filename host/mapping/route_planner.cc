#include "host/mapping/route_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>

#include "common/error.h"

namespace apprentice::mapping {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void requireNode(const NavigationGraph& g, int n, const char* what) {
  if (n < 0 || n >= g.nodeCount()) {
    std::ostringstream msg;
    msg << "route: " << what << " node " << n << " is not in the graph (it has " << g.nodeCount()
        << " nodes)";
    throw Error(msg.str());
  }
}

}  // namespace

double edgeLengthCost(const NavigationGraph& graph, int from, int to) {
  return distance_m(graph.node(from).pose, graph.node(to).pose);
}

Route planRouteToAny(const NavigationGraph& graph, int start, const std::vector<int>& goals,
                     const RouteOptions& options) {
  requireNode(graph, start, "start");
  if (goals.empty()) throw Error("route: no goal node given");
  for (int g : goals) requireNode(graph, g, "goal");
  if (!(options.heuristic_cost_per_m >= 0) || !std::isfinite(options.heuristic_cost_per_m)) {
    std::ostringstream msg;
    msg << "route: heuristic_cost_per_m must be >= 0, got " << options.heuristic_cost_per_m;
    throw Error(msg.str());
  }
  const EdgeCost cost = options.cost ? options.cost : EdgeCost(edgeLengthCost);
  const int n = graph.nodeCount();
  std::vector<char> is_goal(n, 0);
  for (int g : goals) is_goal[g] = 1;
  // Straight-line distance to the nearest goal, times the cost per metre: admissible as long as
  // no edge costs less per metre than that.
  auto heuristic = [&](int node) {
    if (options.heuristic_cost_per_m == 0) return 0.0;
    double best = kInf;
    for (int g : goals) best = std::min(best, distance_m(graph.node(node).pose, graph.node(g).pose));
    return options.heuristic_cost_per_m * best;
  };

  std::vector<double> g_cost(n, kInf);
  std::vector<int> parent(n, -1);
  std::vector<char> closed(n, 0);
  using Entry = std::pair<double, int>;  // (f = g + h, node)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  g_cost[start] = 0;
  open.push({heuristic(start), start});
  Route route;
  int reached = -1;
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (closed[u]) continue;
    closed[u] = 1;
    ++route.expanded;
    if (is_goal[u]) {
      reached = u;
      break;
    }
    for (int v : graph.neighbours(u)) {
      if (closed[v]) continue;
      const double c = cost(graph, u, v);
      if (std::isnan(c) || c < 0) {
        std::ostringstream msg;
        msg << "route: the cost of edge " << u << "-" << v << " is " << c
            << "; costs must be >= 0 (or +infinity for a blocked edge)";
        throw Error(msg.str());
      }
      if (c == kInf) continue;
      if (g_cost[u] + c < g_cost[v]) {
        g_cost[v] = g_cost[u] + c;
        parent[v] = u;
        open.push({g_cost[v] + heuristic(v), v});
      }
    }
  }
  if (reached < 0) {
    std::ostringstream msg;
    msg << "no route from node " << start << " to ";
    if (goals.size() == 1)
      msg << "node " << goals.front();
    else
      msg << "any of " << goals.size() << " goal nodes";
    msg << ": they are not connected by usable edges";
    throw Error(msg.str());
  }
  for (int v = reached; v >= 0; v = parent[v]) route.nodes.push_back(v);
  std::reverse(route.nodes.begin(), route.nodes.end());
  route.cost = g_cost[reached];
  for (size_t i = 0; i + 1 < route.nodes.size(); ++i)
    route.length_m += distance_m(graph.node(route.nodes[i]).pose, graph.node(route.nodes[i + 1]).pose);
  return route;
}

Route planRoute(const NavigationGraph& graph, int start, int goal, const RouteOptions& options) {
  return planRouteToAny(graph, start, {goal}, options);
}

Route planRouteToRoom(const NavigationGraph& graph, int start, const std::string& room_label,
                      const RouteOptions& options) {
  return planRouteToAny(graph, start, graph.room(room_label).nodes, options);
}

}  // namespace apprentice::mapping
