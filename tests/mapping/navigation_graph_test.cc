#include "host/mapping/navigation_graph.h"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/common/expect_error.h"
#include "tests/mapping/walks.h"

namespace apprentice::mapping {
namespace {

using ::testing::ElementsAre;
using walks::threeRoomsInARow;
using walks::walk;

TEST(NavigationGraph, PlacesANodeEveryFixedDistance) {
  const auto straight = walk({{0, 0}, {5, 0}});
  const NavigationGraph g = NavigationGraph::fromTrajectory(straight);
  ASSERT_EQ(g.nodeCount(), 6);  // at 0, 1, 2, 3, 4, 5 m
  for (int i = 0; i < g.nodeCount(); ++i) {
    EXPECT_NEAR(g.node(i).pose.x_m, i, 0.051) << "node " << i;
    EXPECT_FALSE(g.node(i).door);
  }
  ASSERT_EQ(g.edges().size(), 5u);
  for (int i = 0; i + 1 < g.nodeCount(); ++i) {
    EXPECT_TRUE(g.hasEdge(i, i + 1)) << i;
    EXPECT_NEAR(g.edges()[i].length_m, 1.0, 0.051);
  }
  EXPECT_FALSE(g.hasEdge(0, 2));

  GraphBuildParams half;
  half.node_spacing_m = 0.5;
  half.revisit_radius_m = 0.25;
  EXPECT_EQ(NavigationGraph::fromTrajectory(straight, half).nodeCount(), 11);
}

TEST(NavigationGraph, ClosesALoopWhenThePathComesBack) {
  // Around a 4 m x 4 m block and back to the start: 16 nodes on the 16 m perimeter, and the
  // last one joined to the first instead of a 17th node on top of it.
  const NavigationGraph g =
      NavigationGraph::fromTrajectory(walk({{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0}}));
  ASSERT_EQ(g.nodeCount(), 16);
  EXPECT_EQ(g.edges().size(), 16u);
  EXPECT_TRUE(g.hasEdge(15, 0));
  for (int i = 0; i < g.nodeCount(); ++i) EXPECT_EQ(g.neighbours(i).size(), 2u) << "node " << i;
}

TEST(NavigationGraph, WalkingBackReusesTheNodes) {
  const NavigationGraph g = NavigationGraph::fromTrajectory(walk({{0, 0}, {5, 0}, {0, 0}}));
  EXPECT_EQ(g.nodeCount(), 6);
  EXPECT_EQ(g.edges().size(), 5u);
}

TEST(NavigationGraph, ACrossingJoinsBothPaths) {
  // A figure "+" walked as two separate strokes joined at the ends: the second stroke passes
  // through the first one's middle node, so the middle node gets four neighbours.
  const NavigationGraph g = NavigationGraph::fromTrajectory(
      walk({{-2, 0}, {2, 0}, {2, -2}, {0, -2}, {0, 2}}));
  const int centre = g.nearestNode({0, 0});
  EXPECT_LT(g.node(centre).pose.position_m().norm(), 0.06);
  EXPECT_EQ(g.neighbours(centre).size(), 4u);
}

TEST(NavigationGraph, DoorNodesPartitionTheGraphIntoNamedRooms) {
  NavigationGraph g = NavigationGraph::fromTrajectory(walk(threeRoomsInARow()));
  ASSERT_EQ(g.rooms().size(), 3u);
  int doors = 0;
  for (int i = 0; i < g.nodeCount(); ++i) {
    const auto& n = g.node(i);
    if (n.door) {
      ++doors;
      EXPECT_EQ(g.roomOf(i), -1);
      EXPECT_TRUE(std::abs(n.pose.x_m - 4) < 1e-9 || std::abs(n.pose.x_m - 8) < 1e-9) << n.pose.x_m;
    }
  }
  EXPECT_EQ(doors, 2);
  // Every node of a room lies inside that room's walls.
  const std::pair<std::string, std::pair<double, double>> spans[] = {
      {"kitchen", {0, 4}}, {"hall", {4, 8}}, {"study", {8, 12}}};
  for (const auto& [label, span] : spans) {
    const Room& r = g.room(label);
    EXPECT_EQ(r.label, label);
    EXPECT_GE(r.nodes.size(), 3u) << label;
    for (int n : r.nodes) {
      EXPECT_GT(g.node(n).pose.x_m, span.first) << label;
      EXPECT_LT(g.node(n).pose.x_m, span.second) << label;
      EXPECT_EQ(g.roomOf(n), r.id);
    }
  }
  EXPECT_EQ(g.room("kitchen").doors.size(), 1u);
  EXPECT_EQ(g.room("hall").doors.size(), 2u);
  EXPECT_EQ(g.room("study").doors.size(), 1u);
  // The room ids follow the lowest node: the walk starts in the kitchen.
  EXPECT_EQ(g.room("kitchen").id, 0);
  EXPECT_EQ(g.rooms()[g.room("study").id].label, "study");
}

TEST(NavigationGraph, TwoDoorsIntoOneRoomFromTheCorridor) {
  // Fig. 6.8's situation: a corridor along y = 1, a living room north of it entered through a
  // door at x = 1.5 and left through another at x = 3.2, and a lab through a door at x = 8.
  const auto tour = walk({{0, 1, false, "corridor"}, {5, 1}, {1.5, 1}, {1.5, 2, true},
                          {1.5, 4, false, "living room"}, {3.2, 4}, {3.2, 2, true}, {3.2, 1},
                          {8, 1}, {8, 2, true}, {8, 4, false, "lab"}});
  const NavigationGraph g = NavigationGraph::fromTrajectory(tour);
  ASSERT_EQ(g.rooms().size(), 3u);
  EXPECT_EQ(g.room("living room").doors.size(), 2u);
  EXPECT_EQ(g.room("corridor").doors.size(), 3u);
  EXPECT_EQ(g.room("lab").doors.size(), 1u);
  for (int n : g.room("living room").nodes) EXPECT_GT(g.node(n).pose.y_m, 2) << n;
  for (int n : g.room("corridor").nodes) EXPECT_LT(g.node(n).pose.y_m, 2) << n;
}

TEST(NavigationGraph, ALabelGivenAtADoorNamesTheRoomEnteredNext) {
  auto points = threeRoomsInARow();
  points[3].room_label = "";         // not in the middle of the hall...
  points[2].room_label = "hall";     // ...but at its door, on the way in
  const NavigationGraph g = NavigationGraph::fromTrajectory(walk(points));
  for (int n : g.room("hall").nodes) {
    EXPECT_GT(g.node(n).pose.x_m, 4);
    EXPECT_LT(g.node(n).pose.x_m, 8);
  }
}

TEST(NavigationGraph, UnnamedRoomsHaveAnEmptyLabel) {
  auto points = threeRoomsInARow();
  points[3].room_label = "";
  const NavigationGraph g = NavigationGraph::fromTrajectory(walk(points));
  ASSERT_EQ(g.rooms().size(), 3u);
  EXPECT_EQ(g.rooms()[g.roomOf(g.nearestNode({6, 1}))].label, "");
  test::expectErrorNaming([&] { g.room("hall"); }, "unknown room 'hall'");
}

TEST(NavigationGraph, UnknownRoomIsAnErrorListingTheKnownOnes) {
  const NavigationGraph g = NavigationGraph::fromTrajectory(walk(threeRoomsInARow()));
  test::expectErrorIn([&] { g.room("garage"); }, {"'garage'", "hall", "kitchen"});
}

TEST(NavigationGraph, OneLabelInTwoRoomsIsAnError) {
  auto points = threeRoomsInARow();
  points[5].room_label = "kitchen";  // the study called "kitchen" too
  test::expectErrorIn([&] { NavigationGraph::fromTrajectory(walk(points)); }, {"'kitchen'", "two rooms"});
}

TEST(NavigationGraph, TwoLabelsInOneRoomIsAnError) {
  auto points = threeRoomsInARow();
  points[2].door = false;  // the kitchen's door not marked: kitchen and hall are one room
  test::expectErrorIn([&] { NavigationGraph::fromTrajectory(walk(points)); }, {"'kitchen'", "'hall'"});
}

TEST(NavigationGraph, RepeatingALabelInTheSameRoomIsFine) {
  auto points = threeRoomsInARow();
  points[1].room_label = "kitchen";
  points[0].room_label = "kitchen";
  const NavigationGraph g = NavigationGraph::fromTrajectory(walk(points));
  EXPECT_EQ(g.rooms().size(), 3u);
}

TEST(NavigationGraph, NodesAwayFromDoorsSkipTheDoorsNeighbours) {
  const NavigationGraph g = NavigationGraph::fromTrajectory(walk(threeRoomsInARow()));
  const Room& kitchen = g.room("kitchen");  // nodes at 0.5, 1.5, 2.5, 3.5; the door at 4
  ASSERT_EQ(kitchen.nodes.size(), 4u);
  const auto away = g.nodesAwayFromDoors(kitchen.id);
  ASSERT_EQ(away.size(), 3u);
  for (int n : away) EXPECT_LT(g.node(n).pose.x_m, 3) << n;
  test::expectErrorNaming([&] { g.nodesAwayFromDoors(7); }, "room 7");
}

TEST(NavigationGraph, BuildingRejectsBadInput) {
  test::expectErrorNaming([] { NavigationGraph::fromTrajectory({}); }, "empty");
  auto bad = walk({{0, 0}, {3, 0}});
  bad[7].pose.y_m = std::numeric_limits<double>::quiet_NaN();
  test::expectErrorIn([&] { NavigationGraph::fromTrajectory(bad); }, {"sample 7", "y_m"});

  const auto short_walk = walk({{0, 0}, {1, 0}});
  GraphBuildParams p;
  p.node_spacing_m = 0;
  test::expectErrorNaming([&] { NavigationGraph::fromTrajectory(short_walk, p); }, "node_spacing_m");
  p = {};
  p.revisit_radius_m = 1.0;  // not below the spacing
  test::expectErrorNaming([&] { NavigationGraph::fromTrajectory(short_walk, p); }, "revisit_radius_m");
  // A room named at a door that the walk never goes through.
  const auto ends_at_door = walk({{0, 0}, {2, 0}, {3, 0, true, "porch"}});
  test::expectErrorIn([&] { NavigationGraph::fromTrajectory(ends_at_door); },
                      {"'porch'", "door", "ends"});
  // Samples further apart than the revisit radius could jump over a known node (a door).
  const auto sparse = walk({{0, 0}, {3, 0}}, 0.8);
  test::expectErrorIn([&] { NavigationGraph::fromTrajectory(sparse); },
                      {"samples 0 and 1", "revisit_radius_m"});
}

TEST(NavigationGraph, EditingRejectsMisuseAndInvalidatesRooms) {
  NavigationGraph g;
  const int a = g.addNode({0, 0, 0});
  const int b = g.addNode({1, 0, 0});
  const int d = g.addNode({2, 0, 0}, true);
  EXPECT_EQ(a, 0);
  EXPECT_EQ(d, 2);
  test::expectErrorNaming([&] { g.addEdge(a, 5); }, "node 5");
  test::expectErrorNaming([&] { g.addEdge(a, a); }, "itself");
  test::expectErrorNaming([&] { g.addNode({0, std::nan(""), 0}); }, "y_m");
  g.addEdge(a, b);
  g.addEdge(b, a);  // the same edge: nothing new
  g.addEdge(b, d);
  EXPECT_EQ(g.edges().size(), 2u);
  EXPECT_THAT(g.neighbours(b), ElementsAre(a, d));

  test::expectErrorNaming([&] { g.rooms(); }, "partitionRooms");
  test::expectErrorNaming([&] { g.partitionRooms({{d, "porch"}}); }, "door node 2");
  test::expectErrorNaming([&] { g.partitionRooms({{9, "porch"}}); }, "node 9");
  g.partitionRooms({{a, "porch"}});
  EXPECT_TRUE(g.partitioned());
  EXPECT_EQ(g.room("porch").nodes, (std::vector<int>{a, b}));
  EXPECT_EQ(g.room("porch").doors, (std::vector<int>{d}));
  g.addNode({3, 0, 0});
  EXPECT_FALSE(g.partitioned());
  test::expectErrorNaming([&] { g.roomOf(a); }, "partitionRooms");
}

TEST(NavigationGraph, NearestNodeCanSkipDoors) {
  NavigationGraph g;
  g.addNode({0, 0, 0});
  g.addNode({1, 0, 0}, true);
  EXPECT_EQ(g.nearestNode({0.9, 0}), 1);
  EXPECT_EQ(g.nearestNode({0.9, 0}, false), 0);
  NavigationGraph empty;
  test::expectErrorNaming([&] { empty.nearestNode({0, 0}); }, "no node");
}

}  // namespace
}  // namespace apprentice::mapping
