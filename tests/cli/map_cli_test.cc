// `apprentice map follow` and `apprentice map show` as a user runs them: the robot follows the
// simulated person through three rooms of the default home and the map has exactly those rooms
// and doors; the map is shown and drawn (the PNG has content: the grid, rooms coloured, red door
// nodes; objects and their rays when the map has some); the keys the reports print
// (tests/cli/report_keys/map_follow.txt, map_show.txt); one clear error for each bad input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <google/protobuf/struct.pb.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/files.h"
#include "proto/map.pb.h"
#include "tests/cli/report_keys.h"
#include "tests/cli/run_cli.h"

namespace {

using apprentice::test::expectRefusedInOneLine;
using apprentice::test::runCli;
using google::protobuf::Struct;

const std::string kDefaultHome = std::string(APPRENTICE_SOURCE_DIR) + "/examples/home/default_home.json";

// A directory of this test process's own (ctest runs the tests in parallel processes).
std::string tempDir() {
  const std::string dir = ::testing::TempDir() + "/apprentice_map_cli_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

Struct json(const std::string& args) {
  const auto r = runCli(args);
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  Struct s;
  apprentice::parseJson(r.out, s, args);
  return s;
}

void expectKeys(const std::string& json_text, const std::string& name) {
  const auto got = apprentice::test::keyPaths(json_text);
  const auto want = apprentice::test::expectedKeyPaths(name);
  ASSERT_FALSE(want.empty()) << "no key list " << name;
  EXPECT_EQ(got, want) << name << "\nkeys not printed any more:\n"
                       << apprentice::test::missingFrom(want, got) << "keys not printed before:\n"
                       << apprentice::test::missingFrom(got, want);
}

std::set<std::string> roomLabels(const Struct& report) {
  std::set<std::string> labels;
  for (const auto& r : report.fields().at("rooms").list_value().values())
    labels.insert(r.struct_value().fields().at("label").string_value());
  return labels;
}

// Pixels of exactly this colour (BGR).
int pixelsOf(const cv::Mat& image, const cv::Vec3b& colour) {
  int n = 0;
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) n += image.at<cv::Vec3b>(v, u) == colour;
  return n;
}

int distinctColours(const cv::Mat& image) {
  std::set<int> colours;
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3b c = image.at<cv::Vec3b>(v, u);
      colours.insert(c[0] << 16 | c[1] << 8 | c[2]);
    }
  return static_cast<int>(colours.size());
}

TEST(MapCli, FollowThreeRoomsThenShowAndPlot) {
  const std::string dir = tempDir();
  const std::string map = dir + "/home.pb", png = dir + "/map.png";
  // The default home, found without --home.
  const auto follow = runCli("map follow --route 'three rooms' --seed 1 --out " + map + " --json");
  ASSERT_EQ(follow.status, 0) << follow.err;
  expectKeys(follow.out, "map_follow");
  Struct f;
  apprentice::parseJson(follow.out, f, "map follow");
  const auto& ff = f.fields();
  EXPECT_EQ(ff.at("home_id").string_value(), "home-default-1");
  EXPECT_EQ(ff.at("route").string_value(), "three rooms");
  EXPECT_EQ(roomLabels(f), (std::set<std::string>{"living room", "corridor", "bedroom", "kitchen"}));
  EXPECT_EQ(ff.at("rooms").list_value().values_size(), 4);
  // Living room - corridor, corridor - bedroom (passed twice, one node), corridor - kitchen.
  EXPECT_EQ(ff.at("doors").number_value(), 3);
  EXPECT_GT(ff.at("nodes").number_value(), 12);
  for (const auto& r : ff.at("rooms").list_value().values()) {
    EXPECT_GE(r.struct_value().fields().at("nodes").list_value().values_size(), 1);
    EXPECT_GE(r.struct_value().fields().at("doors").list_value().values_size(), 1);
  }
  EXPECT_NEAR(ff.at("distance_travelled_m").number_value(), 21.5, 3);
  EXPECT_EQ(ff.at("bumps").number_value(), 0);
  const auto& scoring = ff.at("scoring").struct_value().fields();
  EXPECT_LT(scoring.at("position_error_max_m").number_value(), 0.10);
  EXPECT_EQ(scoring.at("room_nodes_in_labelled_room").number_value(), scoring.at("room_nodes").number_value());
  ASSERT_TRUE(std::filesystem::exists(map));

  const auto show = runCli("map show " + map + " --plot " + png + " --json");
  ASSERT_EQ(show.status, 0) << show.err;
  expectKeys(show.out, "map_show");
  Struct s;
  apprentice::parseJson(show.out, s, "map show");
  const auto& sf = s.fields();
  EXPECT_EQ(sf.at("home_id").string_value(), "home-default-1");
  EXPECT_EQ(sf.at("plot").string_value(), png);
  EXPECT_EQ(sf.at("nodes").number_value(), ff.at("nodes").number_value());
  EXPECT_EQ(sf.at("doors").number_value(), 3);
  EXPECT_EQ(roomLabels(s), roomLabels(f));
  // The rooms hold the same nodes as when they were mapped.
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(sf.at("rooms").list_value().values(i).DebugString(), ff.at("rooms").list_value().values(i).DebugString());
  EXPECT_EQ(sf.at("objects").list_value().values_size(), 0);
  EXPECT_GT(sf.at("grid").struct_value().fields().at("occupied_cells").number_value(), 500);

  const cv::Mat image = cv::imread(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << png;
  EXPECT_GT(image.cols, 800);  // 12 m x 9 m at 80 pixels a metre
  EXPECT_GT(image.rows, 600);
  double lo = 0, hi = 0;
  cv::minMaxLoc(image.reshape(1), &lo, &hi);
  EXPECT_LT(lo, 10);
  EXPECT_GT(hi, 245);
  EXPECT_GT(distinctColours(image), 50);
  EXPECT_GT(pixelsOf(image, {0, 0, 0}), 2000);      // walls
  EXPECT_GT(pixelsOf(image, {0, 0, 230}), 3 * 100);  // three red door nodes

  // The text form: one line for the map, one per room.
  const auto text = runCli("map show " + map);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("home 'home-default-1'"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("room 'kitchen'"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("objects: none"), std::string::npos) << text.out;
  std::filesystem::remove_all(dir);
}

// A route file instead of one of the home's routes; the report's text names the scoring.
TEST(MapCli, FollowsARouteFile) {
  const std::string dir = tempDir();
  const auto r = runCli("map follow --home " + kDefaultHome + " --route " + std::string(APPRENTICE_SOURCE_DIR) +
                        "/examples/home/routes/living_room_to_kitchen.json --seed 2 --out " + dir + "/lk.pb");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("route 'living room to kitchen'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 rooms"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 door node,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scoring against the simulator's truth"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir);
}

// A map with an object seen from two places: show lists it in its room, and the plot draws the
// object and its two detection rays.
TEST(MapCli, ShowsObjectsAndDrawsTheirRays) {
  const std::string dir = tempDir();
  apprentice::map::Map msg;
  msg.set_home_id("home-test");
  msg.set_home_name("test flat");
  const double xs[] = {0, 1, 2, 3, 4};
  for (int i = 0; i < 5; ++i) {
    auto* n = msg.add_nodes();
    n->set_id(static_cast<uint32_t>(i));
    n->mutable_pose()->set_x_m(xs[i]);
    n->set_door(i == 2);
    n->set_room(i < 2 ? "hall" : i > 2 ? "kitchen" : "");
    if (i > 0) {
      auto* e = msg.add_edges();
      e->set_a(static_cast<uint32_t>(i - 1));
      e->set_b(static_cast<uint32_t>(i));
    }
  }
  msg.add_rooms()->set_label("hall");
  msg.add_rooms()->set_label("kitchen");
  const std::string plain = dir + "/plain.pb";
  apprentice::writeProtoFile(plain, msg);
  auto* cup = msg.add_objects();
  cup->set_name("cup");
  for (int node : {3, 4}) {
    auto* d = cup->add_detections();
    d->set_node(static_cast<uint32_t>(node));
    d->mutable_robot_pose()->set_x_m(xs[node]);
    d->set_bearing_rad(std::atan2(1.5, 3.5 - xs[node]));  // the cup at (3.5, 1.5)
  }
  cup->mutable_position()->set_x_m(3.5);
  cup->mutable_position()->set_y_m(1.5);
  const std::string with_cup = dir + "/cup.pb";
  apprentice::writeProtoFile(with_cup, msg);

  const Struct s = json("map show " + with_cup + " --plot " + dir + "/cup.png --json");
  const auto& objects = s.fields().at("objects").list_value().values();
  ASSERT_EQ(objects.size(), 1);
  const auto& o = objects[0].struct_value().fields();
  EXPECT_EQ(o.at("name").string_value(), "cup");
  EXPECT_EQ(o.at("room").string_value(), "kitchen");
  EXPECT_EQ(o.at("detections").number_value(), 2);
  EXPECT_EQ(o.at("x_m").number_value(), 3.5);
  EXPECT_EQ(s.fields().at("grid").struct_value().fields().at("width").number_value(), 0);
  EXPECT_EQ(roomLabels(s), (std::set<std::string>{"hall", "kitchen"}));

  json("map show " + plain + " --plot " + dir + "/plain.png --json");
  const cv::Mat a = cv::imread(dir + "/cup.png", cv::IMREAD_COLOR), b = cv::imread(dir + "/plain.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_GT(distinctColours(a), 10);
  const cv::Vec3b ray(0, 170, 230), star(0, 90, 0);
  EXPECT_GT(pixelsOf(a, ray), 50);
  EXPECT_EQ(pixelsOf(b, ray), 0);
  EXPECT_GT(pixelsOf(a, star), 20);
  EXPECT_GT(pixelsOf(a, {0, 0, 230}), 100);  // the door node

  const auto text = runCli("map show " + with_cup);
  EXPECT_NE(text.out.find("object 'cup' in 'kitchen', 2 detections, at (3.50, 1.50)"), std::string::npos) << text.out;
  std::filesystem::remove_all(dir);
}

TEST(MapCli, BadInputIsOneClearLine) {
  const std::string dir = tempDir();
  const std::string home_text = apprentice::readFile(kDefaultHome);
  auto writeHome = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = home_text;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string bad_home = writeHome("bad_home.json", "\"thickness_m\": 0.2", "\"thickness_m\": 0");
  const std::string other_home = writeHome("other_home.json", "\"home-default-1\"", "\"home-other-2\"");
  std::ofstream(dir + "/wall_route.json") << R"({"name": "through", "waypoints": [
      {"position": {"x_m": 3.0, "y_m": 3.4}}, {"position": {"x_m": 3.0, "y_m": 6.3}}]})";
  std::ofstream(dir + "/garbage.pb") << "not a map";
  std::ofstream(dir + "/broken_route.json") << R"({"name": 3)";
  const std::string out = " --out " + dir + "/x.pb";

  expectRefusedInOneLine("map follow --route nowhere" + out, "unknown route 'nowhere'");
  expectRefusedInOneLine("map follow --route nowhere" + out, "'three rooms'");
  expectRefusedInOneLine("map follow --home " + bad_home + out, "walls[0].thickness_m is 0");
  expectRefusedInOneLine("map follow --home " + dir + "/none.json" + out, "none.json");
  expectRefusedInOneLine("map follow --route " + dir + "/wall_route.json" + out, "passes through wall");
  expectRefusedInOneLine("map follow --route " + dir + "/broken_route.json" + out, "broken_route.json");
  expectRefusedInOneLine("map follow --out /nonexistent/dir/x.pb", "/nonexistent/dir does not exist");
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.pb"));

  // A map to show: any small map file of the default home.
  apprentice::map::Map msg;
  msg.set_home_id("home-default-1");
  auto* n = msg.add_nodes();
  n->set_id(0);
  n->mutable_pose();
  n->set_room("hall");
  msg.add_rooms()->set_label("hall");
  const std::string map = dir + "/small.pb";
  apprentice::writeProtoFile(map, msg);
  EXPECT_EQ(runCli("map show " + map + " --home " + kDefaultHome).status, 0);
  expectRefusedInOneLine("map show " + map + " --home " + other_home, "not of home 'home-other-2'");
  expectRefusedInOneLine("map show " + dir + "/missing.pb", "missing.pb");
  expectRefusedInOneLine("map show " + dir + "/garbage.pb", "not a valid apprentice.map.Map");
  expectRefusedInOneLine("map show " + map + " --plot " + dir + "/map.pbm2", "not an image file name");
  expectRefusedInOneLine("map show " + map + " --plot /nonexistent/dir/map.png", "/nonexistent/dir does not exist");
  msg.mutable_nodes(0)->set_room("attic");  // a label that is no room of the map
  apprentice::writeProtoFile(map, msg);
  expectRefusedInOneLine("map show " + map, "map " + map);
  std::filesystem::remove_all(dir);
}

}  // namespace
