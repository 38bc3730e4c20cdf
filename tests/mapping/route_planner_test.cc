#include "host/mapping/route_planner.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/common/expect_error.h"
#include "tests/mapping/walks.h"

namespace apprentice::mapping {
namespace {

using ::testing::ElementsAre;

// A 3 x 3 grid of nodes 1 m apart, numbered row by row, joined to their right and upper
// neighbours:
//   6 7 8
//   3 4 5
//   0 1 2
NavigationGraph grid3() {
  NavigationGraph g;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) g.addNode({double(x), double(y), 0});
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      if (x < 2) g.addEdge(3 * y + x, 3 * y + x + 1);
      if (y < 2) g.addEdge(3 * y + x, 3 * y + x + 3);
    }
  return g;
}

TEST(RoutePlanner, FindsTheShortestRoute) {
  const NavigationGraph g = grid3();
  const Route r = planRoute(g, 0, 8);
  EXPECT_EQ(r.nodes.front(), 0);
  EXPECT_EQ(r.nodes.back(), 8);
  EXPECT_EQ(r.nodes.size(), 5u);  // four unit edges, any staircase
  EXPECT_NEAR(r.length_m, 4, 1e-12);
  EXPECT_NEAR(r.cost, 4, 1e-12);
  for (size_t i = 0; i + 1 < r.nodes.size(); ++i) EXPECT_TRUE(g.hasEdge(r.nodes[i], r.nodes[i + 1]));
  const Route self = planRoute(g, 4, 4);
  EXPECT_THAT(self.nodes, ElementsAre(4));
  EXPECT_EQ(self.length_m, 0);
}

TEST(RoutePlanner, ReplaceableCostsChangeTheRoute) {
  const NavigationGraph g = grid3();
  // Blocking the centre forces the way round the edge of the grid.
  RouteOptions avoid_centre;
  avoid_centre.cost = [](const NavigationGraph& gr, int from, int to) {
    if (from == 4 || to == 4) return std::numeric_limits<double>::infinity();
    return edgeLengthCost(gr, from, to);
  };
  const Route r = planRoute(g, 1, 7, avoid_centre);
  EXPECT_NEAR(r.length_m, 4, 1e-12);  // 1-0-3-6-7 or 1-2-5-8-7, not 1-4-7
  for (int n : r.nodes) EXPECT_NE(n, 4);
  EXPECT_NEAR(planRoute(g, 1, 7).length_m, 2, 1e-12);

  // A cost that makes the bottom row ten times dearer: 0 -> 2 goes over the middle row (cost
  // 4) instead of along the bottom (cost 20).
  RouteOptions dear_bottom;
  dear_bottom.cost = [](const NavigationGraph& gr, int from, int to) {
    const double len = edgeLengthCost(gr, from, to);
    return (from < 3 && to < 3) ? 10 * len : len;
  };
  const Route over = planRoute(g, 0, 2, dear_bottom);
  EXPECT_THAT(over.nodes, ElementsAre(0, 3, 4, 5, 2));
  EXPECT_NEAR(over.cost, 4, 1e-12);
  EXPECT_NEAR(over.length_m, 4, 1e-12);
}

TEST(RoutePlanner, AStarAgreesWithDijkstraAndExpandsLess) {
  // Random geometric graphs: the Euclidean heuristic must not change the cost found, and on a
  // long route it saves work.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0, 20);
  int astar_work = 0, dijkstra_work = 0, compared = 0;
  for (int trial = 0; trial < 20; ++trial) {
    NavigationGraph g;
    for (int i = 0; i < 150; ++i) g.addNode({u(rng), u(rng), 0});
    for (int i = 0; i < g.nodeCount(); ++i)
      for (int j = i + 1; j < g.nodeCount(); ++j)
        if (distance_m(g.node(i).pose, g.node(j).pose) < 3.0) g.addEdge(i, j);
    const int start = g.nearestNode({0, 0}), goal = g.nearestNode({20, 20});
    RouteOptions dijkstra;
    dijkstra.heuristic_cost_per_m = 0;
    Route a, d;
    try {
      a = planRoute(g, start, goal);
      d = planRoute(g, start, goal, dijkstra);
    } catch (const Error&) {
      EXPECT_THROW(planRoute(g, start, goal, dijkstra), Error);  // both or neither
      continue;
    }
    EXPECT_NEAR(a.cost, d.cost, 1e-9) << "trial " << trial;
    EXPECT_GE(a.cost, distance_m(g.node(start).pose, g.node(goal).pose) - 1e-9);
    ++compared;
    astar_work += a.expanded;
    dijkstra_work += d.expanded;
  }
  EXPECT_GE(compared, 15);  // most random graphs connect the two corners
  EXPECT_LT(astar_work, dijkstra_work);
}

TEST(RoutePlanner, RoutesToARoomEndAtItsNearestNode) {
  const NavigationGraph g = NavigationGraph::fromTrajectory(walks::walk(walks::threeRoomsInARow()));
  const int start = g.nearestNode({0.5, 1});
  const Route r = planRouteToRoom(g, start, "study");
  EXPECT_EQ(g.roomOf(r.nodes.back()), g.room("study").id);
  // The study's node nearest the way in: just past its door at x = 8.
  EXPECT_NEAR(g.node(r.nodes.back()).pose.x_m, 9, 0.06);
  // The route goes through both doors.
  int doors = 0;
  for (int n : r.nodes) doors += g.node(n).door;
  EXPECT_EQ(doors, 2);
  EXPECT_NEAR(r.length_m, 8.5, 0.1);
  // Already there: the route is the start node alone.
  EXPECT_EQ(planRouteToRoom(g, start, "kitchen").nodes.size(), 1u);
  test::expectErrorNaming([&] { planRouteToRoom(g, start, "garage"); }, "'garage'");
}

TEST(RoutePlanner, NoRouteIsAClearError) {
  NavigationGraph g = grid3();
  const int island = g.addNode({10, 10, 0});
  test::expectErrorIn([&] { planRoute(g, 0, island); }, {"no route from node 0 to node 9"});
  RouteOptions all_blocked;
  all_blocked.cost = [](const NavigationGraph&, int, int) { return std::numeric_limits<double>::infinity(); };
  test::expectErrorNaming([&] { planRoute(g, 0, 8, all_blocked); }, "no route");
}

TEST(RoutePlanner, RejectsMisuse) {
  const NavigationGraph g = grid3();
  test::expectErrorNaming([&] { planRoute(g, 0, 42); }, "node 42");
  test::expectErrorNaming([&] { planRoute(g, -1, 3); }, "node -1");
  RouteOptions negative;
  negative.cost = [](const NavigationGraph&, int, int) { return -1.0; };
  test::expectErrorIn([&] { planRoute(g, 0, 8, negative); }, {"edge 0-", "-1"});
  RouteOptions nan_cost;
  nan_cost.cost = [](const NavigationGraph&, int, int) { return std::nan(""); };
  test::expectErrorNaming([&] { planRoute(g, 0, 8, nan_cost); }, "nan");
  RouteOptions bad_heuristic;
  bad_heuristic.heuristic_cost_per_m = -0.5;
  test::expectErrorNaming([&] { planRoute(g, 0, 8, bad_heuristic); }, "heuristic_cost_per_m");
  test::expectErrorNaming([&] { planRouteToAny(g, 0, {}); }, "no goal");
}

}  // namespace
}  // namespace apprentice::mapping
