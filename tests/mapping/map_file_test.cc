#include "host/mapping/map_file.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "common/files.h"
#include "tests/common/expect_error.h"
#include "tests/mapping/walks.h"

namespace apprentice::mapping {
namespace {

namespace fs = std::filesystem;
namespace pb = ::apprentice::map;

// A detection of an object at `object` by a robot at node `node` facing `heading_rad`.
Detection seen(const NavigationGraph& g, int node, double heading_rad, const Eigen::Vector2d& object,
               double time_s) {
  Pose2 pose = g.node(node).pose;
  pose.theta_rad = heading_rad;
  const Eigen::Vector2d d = object - pose.position_m();
  return {node, pose, wrapToPi_rad(std::atan2(d.y(), d.x()) - heading_rad), time_s};
}

// Three rooms in a row; a mug in the kitchen seen from two nodes and triangulated, a book in
// the study seen once.
HomeMap sampleMap() {
  HomeMap m;
  m.home_id = "home-7f3a";
  m.home_name = "flat, 3rd floor";
  m.graph = NavigationGraph::fromTrajectory(walks::walk(walks::threeRoomsInARow()));
  const Eigen::Vector2d mug(2.0, 2.5), book(10.5, 0.0);
  MapObject mug_obj{"mug", {seen(m.graph, 0, 0.3, mug, 12.5), seen(m.graph, 3, 2.0, mug, 40.0)}, {}};
  EXPECT_TRUE(triangulateObject(mug_obj).valid);
  m.objects.push_back(mug_obj);
  m.objects.push_back({"book", {seen(m.graph, m.graph.nearestNode({10, 1}), -1.0, book, 95.0)}, {}});
  return m;
}

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("mapping_test_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

TEST(MapFile, SavesAndLoadsTheWholeMap) {
  const HomeMap m = sampleMap();
  TempDir dir;
  const std::string path = dir.file("home.pb");
  saveMap(path, m);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const HomeMap back = loadMap(path);
  EXPECT_EQ(back.home_id, m.home_id);
  EXPECT_EQ(back.home_name, m.home_name);
  ASSERT_EQ(back.graph.nodeCount(), m.graph.nodeCount());
  for (int i = 0; i < m.graph.nodeCount(); ++i) {
    EXPECT_EQ(back.graph.node(i).pose.x_m, m.graph.node(i).pose.x_m);
    EXPECT_EQ(back.graph.node(i).pose.y_m, m.graph.node(i).pose.y_m);
    EXPECT_EQ(back.graph.node(i).pose.theta_rad, m.graph.node(i).pose.theta_rad);
    EXPECT_EQ(back.graph.node(i).door, m.graph.node(i).door);
  }
  ASSERT_EQ(back.graph.edges().size(), m.graph.edges().size());
  for (const auto& e : m.graph.edges()) EXPECT_TRUE(back.graph.hasEdge(e.a, e.b));
  ASSERT_EQ(back.graph.rooms().size(), 3u);
  for (const char* label : {"kitchen", "hall", "study"})
    EXPECT_EQ(back.graph.room(label).nodes, m.graph.room(label).nodes) << label;
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(back.objects[0].name, "mug");
  ASSERT_EQ(back.objects[0].detections.size(), 2u);
  EXPECT_EQ(back.objects[0].detections[1].node, 3);
  EXPECT_EQ(back.objects[0].detections[1].bearing_rad, m.objects[0].detections[1].bearing_rad);
  EXPECT_EQ(back.objects[0].detections[1].time_s, 40.0);
  EXPECT_EQ(back.objects[0].detections[1].robot_pose.theta_rad, 2.0);
  ASSERT_TRUE(back.objects[0].position_m.has_value());
  EXPECT_NEAR((*back.objects[0].position_m - Eigen::Vector2d(2.0, 2.5)).norm(), 0, 1e-9);
  EXPECT_FALSE(back.objects[1].position_m.has_value());
}

TEST(MapFile, AMapOfAnotherHomeIsRefused) {
  TempDir dir;
  const std::string path = dir.file("home.pb");
  saveMap(path, sampleMap());
  EXPECT_EQ(loadMapOfHome(path, "home-7f3a").home_id, "home-7f3a");
  test::expectErrorIn([&] { loadMapOfHome(path, "home-0b11"); }, {path, "'home-7f3a'", "'home-0b11'"});
}

TEST(MapFile, UnreadableFilesNameThePath) {
  TempDir dir;
  test::expectErrorNaming([&] { loadMap(dir.file("missing.pb")); }, "missing.pb");
  writeFileAtomic(dir.file("junk.pb"), "\xff\xff\xff not a map");
  test::expectErrorNaming([&] { loadMap(dir.file("junk.pb")); }, "junk.pb");
}

TEST(MapFile, NodeIdsAreRenumberedInFileOrder) {
  pb::Map msg = toProto(sampleMap());
  // Give the nodes ids 100, 110, ... and follow them in edges and detections.
  auto renumber = [](uint32_t id) { return 100 + 10 * id; };
  for (auto& n : *msg.mutable_nodes()) n.set_id(renumber(n.id()));
  for (auto& e : *msg.mutable_edges()) {
    e.set_a(renumber(e.a()));
    e.set_b(renumber(e.b()));
  }
  for (auto& o : *msg.mutable_objects())
    for (auto& d : *o.mutable_detections()) d.set_node(renumber(d.node()));
  const HomeMap m = fromProto(msg, "renumbered.pb");
  EXPECT_EQ(m.objects[0].detections[1].node, 3);
  EXPECT_EQ(m.graph.edges().size(), sampleMap().graph.edges().size());
  EXPECT_TRUE(m.graph.hasEdge(0, 1));
}

// Each kind of fault in a map file is its own clear error: mutate a good map, check the message.
struct Fault {
  const char* name;
  std::function<void(pb::Map&)> mutate;
  std::vector<std::string> message;  // substrings the error must contain
};

TEST(MapFile, EachFaultIsAClearError) {
  const pb::Map good = toProto(sampleMap());
  ASSERT_NO_THROW(fromProto(good, "home.pb"));
  const int kitchen_node = 1, door_node = 4;  // node 0..3 kitchen, 4 the kitchen's door
  ASSERT_TRUE(good.nodes(door_node).door());
  const std::vector<Fault> faults = {
      {"no home id", [](pb::Map& m) { m.clear_home_id(); }, {"home_id"}},
      {"duplicate node id", [](pb::Map& m) { m.mutable_nodes(2)->set_id(1); }, {"node id 1", "twice"}},
      {"nan pose", [](pb::Map& m) { m.mutable_nodes(3)->mutable_pose()->set_x_m(std::nan("")); },
       {"node 3", "x_m"}},
      {"infinite heading",
       [](pb::Map& m) { m.mutable_nodes(5)->mutable_pose()->set_theta_rad(INFINITY); },
       {"node 5", "theta_rad"}},
      {"no pose", [](pb::Map& m) { m.mutable_nodes(5)->clear_pose(); }, {"node 5", "pose"}},
      {"edge to a missing node", [](pb::Map& m) { m.mutable_edges(2)->set_b(77); },
       {"edge 2", "node 77"}},
      {"edge to itself", [](pb::Map& m) { m.mutable_edges(2)->set_b(m.edges(2).a()); },
       {"edge 2", "itself"}},
      {"edge twice", [](pb::Map& m) { *m.add_edges() = m.edges(0); }, {"edge", "twice"}},
      {"unknown room label",
       [=](pb::Map& m) { m.mutable_nodes(kitchen_node)->set_room("kitchenn"); },
       {"node 1", "'kitchenn'", "unknown"}},
      {"room listed twice", [](pb::Map& m) { *m.add_rooms() = m.rooms(0); }, {"room", "twice"}},
      {"room without a label", [](pb::Map& m) { m.add_rooms(); }, {"room 3", "label"}},
      {"labelled door", [=](pb::Map& m) { m.mutable_nodes(door_node)->set_room("kitchen"); },
       {"door node 4", "'kitchen'"}},
      {"two labels in one room",
       [=](pb::Map& m) { m.mutable_nodes(kitchen_node)->set_room("hall"); },
       {"'kitchen'", "'hall'"}},
      {"unlabelled node in a named room",
       [=](pb::Map& m) { m.mutable_nodes(kitchen_node)->clear_room(); },
       {"node 1", "'kitchen'"}},
      {"one label on two rooms",
       [=](pb::Map& m) {
         for (auto& n : *m.mutable_nodes())
           if (n.room() == "study") n.set_room("kitchen");
       },
       {"'kitchen'", "two rooms"}},
      {"room without nodes", [](pb::Map& m) { m.add_rooms()->set_label("garage"); },
       {"'garage'", "no node"}},
      {"detection without a pose",
       [](pb::Map& m) { m.mutable_objects(0)->mutable_detections(0)->clear_robot_pose(); },
       {"'mug'", "detection 0", "robot_pose"}},
      {"object without a name", [](pb::Map& m) { m.mutable_objects(1)->clear_name(); },
       {"object 1", "name"}},
      {"detection at a missing node",
       [](pb::Map& m) { m.mutable_objects(0)->mutable_detections(1)->set_node(999); },
       {"object 0 'mug'", "detection 1", "node 999"}},
      {"nan bearing",
       [](pb::Map& m) { m.mutable_objects(0)->mutable_detections(0)->set_bearing_rad(NAN); },
       {"'mug'", "detection 0", "bearing_rad"}},
      {"negative time",
       [](pb::Map& m) { m.mutable_objects(1)->mutable_detections(0)->set_time_s(-3); },
       {"'book'", "time_s", "-3"}},
      {"nan robot pose",
       [](pb::Map& m) {
         m.mutable_objects(1)->mutable_detections(0)->mutable_robot_pose()->set_y_m(NAN);
       },
       {"'book'", "detection 0", "y_m"}},
      {"nan position",
       [](pb::Map& m) { m.mutable_objects(0)->mutable_position()->set_y_m(NAN); },
       {"'mug'", "position", "y_m"}},
  };
  for (const Fault& f : faults) {
    pb::Map bad = good;
    f.mutate(bad);
    std::vector<std::string> fragments = f.message;
    fragments.push_back("home.pb");
    SCOPED_TRACE(f.name);
    test::expectErrorIn([&] { fromProto(bad, "home.pb"); }, fragments);
  }
}

TEST(HomeMap, ObjectsAreStoredRoomByRoom) {
  const HomeMap m = sampleMap();
  EXPECT_EQ(roomOfObject(m, m.objects[0]), m.graph.room("kitchen").id);
  EXPECT_EQ(roomOfObject(m, m.objects[1]), m.graph.room("study").id);
  EXPECT_EQ(objectsInRoom(m, "kitchen"), std::vector<int>{0});
  EXPECT_EQ(objectsInRoom(m, "study"), std::vector<int>{1});
  EXPECT_TRUE(objectsInRoom(m, "hall").empty());
  test::expectErrorNaming([&] { objectsInRoom(m, "garage"); }, "'garage'");
}

TEST(HomeMap, TriangulatesFromTheDetections) {
  HomeMap m = sampleMap();
  MapObject& mug = m.objects[0];
  ASSERT_TRUE(mug.position_m.has_value());
  EXPECT_NEAR((*mug.position_m - Eigen::Vector2d(2.0, 2.5)).norm(), 0, 1e-9);
  // Seen once: no position, and an earlier one is kept.
  MapObject& book = m.objects[1];
  const Triangulation once = triangulateObject(book);
  EXPECT_FALSE(once.valid);
  EXPECT_FALSE(book.position_m.has_value());
  // A second view from the other end of the study fixes it.
  book.detections.push_back(seen(m.graph, m.graph.nearestNode({9, 1}), 0.5, {10.5, 0.0}, 120));
  ASSERT_TRUE(triangulateObject(book).valid);
  EXPECT_NEAR((*book.position_m - Eigen::Vector2d(10.5, 0.0)).norm(), 0, 1e-9);
}

TEST(HomeMap, RequireHomeNamesBothHomes) {
  const HomeMap m = sampleMap();
  EXPECT_NO_THROW(requireHome(m, "home-7f3a", "home.pb"));
  test::expectErrorIn([&] { requireHome(m, "other", "home.pb"); }, {"home.pb", "'home-7f3a'", "'other'"});
}

}  // namespace
}  // namespace apprentice::mapping
