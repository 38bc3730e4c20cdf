// Odometry, the occupancy grid, scan matching, SLAM and localization, person following and the
// tour recorder, on known answers and on tours of the simulated default home. Every tour runs in
// simulated time with fixed seeds: nothing here depends on how fast the machine is.
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"
#include "host/cli/home_tour.h"
#include "host/mapping/map_file.h"

namespace apprentice::mapping {
namespace {

namespace hm = apprentice::sim::home;
const std::string kDefaultHome = std::string(APPRENTICE_SOURCE_DIR) + "/examples/home/default_home.json";
constexpr double kDeg = M_PI / 180;

TEST(WheelOdometry, KnownAnswers) {
  const OdometryParams p;  // r 0.1 m, track 0.5 m, 2048 ticks per turn
  const double ticks_per_m = p.ticks_per_rev / (2 * M_PI * p.wheel_radius_m);
  WheelOdometry odo(p);
  odo.update(100, -50);  // the first counts are the reference
  const int32_t metre = static_cast<int32_t>(std::lround(ticks_per_m));
  odo.update(100 + metre, -50 + metre);
  EXPECT_NEAR(odo.pose().x_m, 1.0, 1e-3);
  EXPECT_NEAR(odo.pose().y_m, 0.0, 1e-9);
  // Turning on the spot by 90 degrees: each wheel covers a quarter of the track's circle.
  const int32_t quarter = static_cast<int32_t>(std::lround(M_PI / 2 * p.track_m / 2 * ticks_per_m));
  odo.update(100 + metre - quarter, -50 + metre + quarter);
  EXPECT_NEAR(odo.pose().theta_rad, M_PI / 2, 2e-3);
  EXPECT_NEAR(odo.pose().x_m, 1.0, 1e-3);
  // Counters wrapping past INT32_MAX move on normally.
  WheelOdometry wrap(p);
  const int32_t near_max = std::numeric_limits<int32_t>::max() - 10;
  wrap.update(near_max, near_max);
  const int32_t after = static_cast<int32_t>(static_cast<uint32_t>(near_max) + static_cast<uint32_t>(metre));
  wrap.update(after, after);
  EXPECT_NEAR(wrap.pose().x_m, 1.0, 1e-3);
  EXPECT_THROW(WheelOdometry(OdometryParams{0, 0.5, 2048}), Error);
}

TEST(Pose2Algebra, ComposeAndBetweenAreInverse) {
  const Pose2 a{1, 2, 0.5}, b{-0.3, 0.7, -2.9};
  const Pose2 c = compose(a, between(a, b));
  EXPECT_NEAR(c.x_m, b.x_m, 1e-12);
  EXPECT_NEAR(c.y_m, b.y_m, 1e-12);
  EXPECT_NEAR(wrapToPi_rad(c.theta_rad - b.theta_rad), 0, 1e-12);
}

LaserScan toHost(const hm::LaserScanData& s) {
  return {s.angle_min_rad, s.angle_increment_rad, s.max_range_m, s.mount_forward_m, s.ranges_m};
}

// A map of the living room from scans at known poses (no SLAM): the base of the matcher tests.
OccupancyGrid livingRoomGrid(const hm::FloorPlan& plan) {
  OccupancyGrid grid(Eigen::Vector2d(3, 2), 10);
  hm::LaserParams lp;
  lp.field_of_view_rad = 2 * M_PI;
  hm::LaserScanner laser(plan, lp, 5);
  for (int k = 0; k < 12; ++k) {
    const hm::Pose2 pose{2.5 + 0.25 * (k % 4), 3.2 - 0.1 * (k / 4), 0.5 * k};
    grid.insertScan({pose.x_m, pose.y_m, pose.theta_rad}, toHost(laser.scan(pose)));
  }
  return grid;
}

TEST(OccupancyGrid, ScansMarkWallsOccupiedAndTheRoomFree) {
  const hm::FloorPlan plan = hm::loadHome(kDefaultHome);
  const OccupancyGrid grid = livingRoomGrid(plan);
  auto at = [&](double x, double y) { return grid.cellOf({x, y}); };
  // The south wall's inner face is at y = 0.1 (wall centre 0, 0.2 thick): its cells are hit.
  const auto wall = at(4.5, 0.11);
  EXPECT_TRUE(grid.occupied(wall.x(), wall.y()));
  const auto inside = at(4.5, 1.5);
  EXPECT_TRUE(grid.free(inside.x(), inside.y()));
  const auto beyond = at(4.5, -1.0);  // behind the outer wall: never seen
  EXPECT_EQ(grid.logOdds(beyond.x(), beyond.y()), 0.f);
  const OccupancyGrid small = grid.cropped();
  EXPECT_LT(small.width(), grid.width());
  const auto w2 = small.cellOf({4.5, 0.11});
  EXPECT_TRUE(small.occupied(w2.x(), w2.y()));
}

TEST(ScanMatcher, RecoversAKnownOffset) {
  const hm::FloorPlan plan = hm::loadHome(kDefaultHome);
  const LikelihoodField field(livingRoomGrid(plan));
  hm::LaserScanner laser(plan, hm::LaserParams{}, 9);
  const hm::Pose2 truth{3.1, 2.9, -0.4};
  const auto points = scanEndpoints(toHost(laser.scan(truth)), 2);
  for (const Pose2 off : {Pose2{0.08, -0.06, 0.04}, Pose2{-0.1, 0.1, -0.06}, Pose2{0.0, 0.12, 0.0}}) {
    const Pose2 guess{truth.x_m + off.x_m, truth.y_m + off.y_m, truth.theta_rad + off.theta_rad};
    const MatchResult m = matchScan(field, points, guess);
    EXPECT_NEAR(m.pose.x_m, truth.x_m, 0.02);
    EXPECT_NEAR(m.pose.y_m, truth.y_m, 0.02);
    EXPECT_NEAR(wrapToPi_rad(m.pose.theta_rad - truth.theta_rad), 0, 0.5 * kDeg);
    EXPECT_GT(m.score, 0.7);
  }
}

TEST(PersonFollower, KeepsAboutAMetreBehind) {
  PersonFollower follower;
  Pose2 robot{0, 0, 0};
  Eigen::Vector2d person(1.0, 0);
  double gap_sum = 0;
  int n = 0;
  for (int i = 0; i < 2000; ++i) {  // 40 s at 50 Hz, the person at 0.5 m/s, then a left turn
    const double t = i * 0.02;
    person = t < 20 ? Eigen::Vector2d(1.0 + 0.5 * t, 0) : Eigen::Vector2d(11.0, 0.5 * (t - 20));
    const Eigen::Vector2d d = person - robot.position_m();
    PersonSighting s{true, d.norm(), wrapToPi_rad(std::atan2(d.y(), d.x()) - robot.theta_rad)};
    const BaseCommand c = follower.update(robot, s, 0.02);
    EXPECT_LE(c.speed_mps, 0.6 + 1e-9);
    robot.x_m += c.speed_mps * 0.02 * std::cos(robot.theta_rad);
    robot.y_m += c.speed_mps * 0.02 * std::sin(robot.theta_rad);
    robot.theta_rad = wrapToPi_rad(robot.theta_rad + c.turn_rate_radps * 0.02);
    if (t > 5 && t < 19) gap_sum += d.norm(), ++n;
  }
  EXPECT_NEAR(gap_sum / n, 1.0, 0.25);
  // Round the corner it went where the person went: near x = 11, not cutting across.
  EXPECT_NEAR(robot.x_m, 11.0, 0.2);
  EXPECT_GT(robot.y_m, 7.0);
}

TEST(TourRecorder, AttachesRemarksWhereThePersonSpoke) {
  TourRecorder rec;
  // The person, a metre ahead, says "door" at x = 1.5 and names the kitchen at x = 2.5.
  for (int i = 0; i <= 80; ++i) {
    const Pose2 robot{0.05 * i, 0, 0};
    if (i == 10) rec.heard(true, "", robot, {true, 1.0, 0.0});
    if (i == 30) rec.heard(false, "kitchen", robot, {true, 1.0, 0.0});
    rec.addPose(robot);
  }
  int door = -1, label = -1;
  for (size_t i = 0; i < rec.samples().size(); ++i) {
    if (rec.samples()[i].door) door = static_cast<int>(i);
    if (rec.samples()[i].room_label == "kitchen") label = static_cast<int>(i);
  }
  ASSERT_GE(door, 0);
  ASSERT_GE(label, 0);
  EXPECT_NEAR(rec.samples()[door].pose.x_m, 1.5, 0.1);
  EXPECT_NEAR(rec.samples()[label].pose.x_m, 2.5, 0.1);
  EXPECT_EQ(rec.pending(), 0);

  // Said out of sight (round a door frame): anchored where the person was last seen.
  TourRecorder round_corner;
  round_corner.saw({0, 0, 0}, {true, 1.0, 0.0});
  round_corner.heard(false, "hall", {0.2, 0, 0}, {false, 0, 0});
  EXPECT_NEAR(round_corner.lastAnchor_m().x(), 1.0, 1e-12);
}

// The robot follows the person through the living room, the corridor, the bedroom and the
// kitchen; the graph built from its own estimate splits into exactly those rooms at the doors
// the person named, and every node away from a doorway is in the room its label says.
TEST(HomeTour, RoomsPartitionAtTheDoorsWhenFollowedThroughThreeRooms) {
  const hm::FloorPlan plan = hm::loadHome(kDefaultHome);
  tour::TourConfig cfg;
  cfg.route = "three rooms";
  cfg.seed = 11;
  const auto out = tour::runTour(plan, cfg);
  ASSERT_TRUE(out.finished);
  EXPECT_EQ(out.bumps, 0);
  const NavigationGraph g = NavigationGraph::fromTrajectory(out.samples);
  std::set<std::string> labels;
  for (const auto& r : g.rooms()) labels.insert(r.label);
  EXPECT_EQ(labels, (std::set<std::string>{"living room", "corridor", "bedroom", "kitchen"}));
  EXPECT_EQ(g.rooms().size(), 4u);
  int doors = 0;
  const auto& s = plan.description().robot_start();
  const hm::Pose2 start{s.x_m(), s.y_m(), s.theta_rad()};
  for (int n = 0; n < g.nodeCount(); ++n) {
    const Eigen::Vector2d home = tour::toHome(start, g.node(n).pose);
    if (g.node(n).door) {
      ++doors;
      continue;
    }
    double to_door = 1e9;
    for (const auto& d : plan.description().doors())
      to_door = std::min(to_door, (home - Eigen::Vector2d(d.center().x_m(), d.center().y_m())).norm());
    if (to_door < 0.3) continue;  // a node in the doorway may fall either side of the door mark
    EXPECT_EQ(g.rooms()[g.roomOf(n)].label, plan.roomAt(home)) << "node " << n << " at " << home.transpose();
  }
  EXPECT_EQ(doors, 3);  // living room - corridor, bedroom - corridor (passed twice), corridor - kitchen

  // The map file keeps the grid: localizing against the reloaded map gives the same poses.
  HomeMap map;
  map.home_id = plan.id();
  map.graph = g;
  map.grid = out.grid;
  const std::string path = ::testing::TempDir() + "/three_rooms_map.pb";
  saveMap(path, map);
  const HomeMap loaded = loadMapOfHome(path, plan.id());
  ASSERT_TRUE(loaded.grid.has_value());
  EXPECT_EQ(loaded.grid->cells(), out.grid->cells());
  EXPECT_EQ(loaded.graph.rooms().size(), 4u);
  cfg.duration_s = 20;
  cfg.seed = 12;
  const auto a = tour::runTour(plan, cfg, &*out.grid);
  const auto b = tour::runTour(plan, cfg, &*loaded.grid);
  ASSERT_EQ(a.estimate.size(), b.estimate.size());
  for (size_t i = 0; i < a.estimate.size(); ++i) {
    ASSERT_EQ(a.estimate[i].x_m, b.estimate[i].x_m) << i;
    ASSERT_EQ(a.estimate[i].theta_rad, b.estimate[i].theta_rad) << i;
  }
}

TEST(MapFile, RefusesABadGrid) {
  apprentice::map::Map msg;
  msg.set_home_id("h");
  auto* g = msg.mutable_grid();
  g->set_resolution_m(0.05);
  g->set_width(3);
  g->set_height(2);
  for (int i = 0; i < 5; ++i) g->add_log_odds(0);
  try {
    fromProto(msg, "m.pb");
    FAIL() << "accepted a short grid";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "map m.pb: grid has 5 log_odds for 3 x 2 cells");
  }
  g->add_log_odds(std::numeric_limits<float>::quiet_NaN());
  try {
    fromProto(msg, "m.pb");
    FAIL() << "accepted a NaN";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "map m.pb: grid log_odds[5] is not finite");
  }
  g->set_log_odds(5, 1.f);
  g->set_resolution_m(0);
  EXPECT_THROW(fromProto(msg, "m.pb"), Error);
}

// SLAM on a short tour, then localization against its map while the tour is walked again:
// position and heading errors against the simulator's truth within the bounds.
TEST(HomeTour, SlamAndLocalizationErrorBounds) {
  const hm::FloorPlan plan = hm::loadHome(kDefaultHome);
  tour::TourConfig cfg;
  cfg.route = "three rooms";
  cfg.seed = 21;
  const auto mapped = tour::runTour(plan, cfg);
  ASSERT_TRUE(mapped.finished);
  EXPECT_LT(mapped.maxPositionError_m(), 0.10);
  EXPECT_LT(mapped.maxHeadingError_rad(), 3 * kDeg);
  cfg.seed = 22;
  cfg.duration_s = 60;
  const auto run = tour::runTour(plan, cfg, &*mapped.grid);
  ASSERT_TRUE(run.finished);
  EXPECT_GE(run.truth.size(), 600u);
  EXPECT_LT(run.maxPositionError_m(), 0.10);
  EXPECT_LT(run.maxHeadingError_rad(), 5 * kDeg);
  EXPECT_LT(run.rmsPositionError_m(), 0.07);
}

TEST(MapLocalizer, FindsThePoseFromARoughHint) {
  const hm::FloorPlan plan = hm::loadHome(kDefaultHome);
  const OccupancyGrid grid = livingRoomGrid(plan);
  hm::LaserScanner laser(plan, hm::LaserParams{}, 4);
  const hm::Pose2 truth{3.4, 2.6, 0.3};
  MapLocalizer loc(grid, {});
  const Pose2 hint{truth.x_m + 0.4, truth.y_m - 0.3, truth.theta_rad + 0.2};
  const double score = loc.initialize(hint, {}, toHost(laser.scan(truth)));
  EXPECT_GT(score, 0.6);
  EXPECT_NEAR(loc.pose().x_m, truth.x_m, 0.03);
  EXPECT_NEAR(loc.pose().y_m, truth.y_m, 0.03);
  EXPECT_NEAR(wrapToPi_rad(loc.pose().theta_rad - truth.theta_rad), 0, 1 * kDeg);
  EXPECT_THROW(MapLocalizer(OccupancyGrid(), {}), Error);
}

}  // namespace
}  // namespace apprentice::mapping
