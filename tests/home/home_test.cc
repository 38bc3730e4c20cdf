// The simulated home: the floor plan and its validation, the laser's ray casting, the base's
// limits, bump stop and encoders, and the guiding person.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/files.h"
#include "sim/home/diff_drive_base.h"
#include "sim/home/floor_plan.h"
#include "sim/home/laser_scanner.h"
#include "sim/home/walking_person.h"

namespace apprentice::sim::home {
namespace {

namespace pb = apprentice::home;
const std::string kDefaultHome = std::string(APPRENTICE_SOURCE_DIR) + "/examples/home/default_home.json";

pb::Point2 P(double x, double y) {
  pb::Point2 p;
  p.set_x_m(x);
  p.set_y_m(y);
  return p;
}
void addWall(pb::Home& h, double x0, double y0, double x1, double y1, double t) {
  auto* w = h.add_walls();
  *w->mutable_start() = P(x0, y0);
  *w->mutable_end() = P(x1, y1);
  w->set_thickness_m(t);
}
void addRoom(pb::Home& h, const std::string& name, double x0, double y0, double x1, double y1) {
  auto* r = h.add_rooms();
  r->set_name(name);
  for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) *r->add_outline() = P(x, y);
}

// A square room 4 m x 4 m round the origin: wall centre lines at +-2 m, 0.2 m thick, so the
// inner faces are at +-1.9 m.
pb::Home squareRoom() {
  pb::Home h;
  h.set_id("square");
  addWall(h, -2, -2, 2, -2, 0.2);
  addWall(h, 2, -2, 2, 2, 0.2);
  addWall(h, 2, 2, -2, 2, 0.2);
  addWall(h, -2, 2, -2, -2, 0.2);
  addRoom(h, "room", -2, -2, 2, 2);
  return h;
}

std::string errorOf(const pb::Home& h) {
  try {
    FloorPlan plan(h);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FloorPlan, DefaultHomeValidates) {
  const FloorPlan plan = loadHome(kDefaultHome);
  EXPECT_EQ(plan.id(), "home-default-1");
  const auto rooms = plan.roomNames();
  EXPECT_EQ(rooms.size(), 5u);
  EXPECT_EQ(plan.roomAt({3, 2}), "living room");
  EXPECT_EQ(plan.roomAt({9, 2}), "kitchen");
  EXPECT_EQ(plan.roomAt({6, 4.7}), "corridor");
  EXPECT_EQ(plan.roomAt({3, 7}), "bedroom");
  EXPECT_EQ(plan.roomAt({9, 7}), "study");
  EXPECT_EQ(plan.roomAt({20, 20}), "");
  // Realistic sizes: doors 1 m, the corridor 1.4 m between wall centre lines.
  for (const auto& d : plan.description().doors()) EXPECT_NEAR(d.width_m(), 1.0, 1e-9);
  EXPECT_NO_THROW(plan.route("patrol"));
  EXPECT_NO_THROW(plan.route("three rooms"));
  EXPECT_THROW(plan.route("garden"), Error);
}

TEST(FloorPlan, BadInputNamesTheField) {
  pb::Home h = squareRoom();
  h.mutable_walls(1)->set_thickness_m(0);
  EXPECT_NE(errorOf(h).find("walls[1].thickness_m is 0"), std::string::npos) << errorOf(h);

  h = squareRoom();
  h.clear_id();
  EXPECT_NE(errorOf(h).find("id is empty"), std::string::npos) << errorOf(h);

  h = squareRoom();
  h.add_furniture()->set_name("ghost");
  EXPECT_NE(errorOf(h).find("furniture[0] ('ghost') has no shape"), std::string::npos) << errorOf(h);

  // A door where the wall has no gap.
  h = squareRoom();
  addRoom(h, "hall", 2, -2, 4, 2);
  auto* d = h.add_doors();
  *d->mutable_center() = P(2, 0);
  d->set_width_m(0.9);
  d->set_room_a("room");
  d->set_room_b("hall");
  EXPECT_NE(errorOf(h).find("doors[0] (room - hall) at (2, 0): the gap is only 0 m wide"), std::string::npos)
      << errorOf(h);
  d->set_room_b("garage");
  EXPECT_NE(errorOf(h).find("doors[0].room_b names room 'garage', which is not one of the rooms"),
            std::string::npos) << errorOf(h);

  // Overlapping rooms.
  h = squareRoom();
  addRoom(h, "overlap", 0, 0, 3, 3);
  EXPECT_NE(errorOf(h).find("overlap"), std::string::npos) << errorOf(h);

  // A route through a wall.
  h = squareRoom();
  auto* r = h.add_routes();
  r->set_name("out");
  *r->add_waypoints()->mutable_position() = P(0, 0);
  *r->add_waypoints()->mutable_position() = P(3, 0);
  EXPECT_NE(errorOf(h).find("routes[0] ('out') leg 0 -> 1 passes through wall 1"), std::string::npos)
      << errorOf(h);

  // A room named where it is not; a door said where there is none.
  h = squareRoom();
  r = h.add_routes();
  r->set_name("walk");
  auto* w = r->add_waypoints();
  *w->mutable_position() = P(0, 0);
  w->set_door(true);
  *r->add_waypoints()->mutable_position() = P(1, 0);
  EXPECT_NE(errorOf(h).find("says 'door' at (0, 0), where there is no door"), std::string::npos) << errorOf(h);

  // A start inside furniture.
  h = squareRoom();
  auto* f = h.add_furniture();
  f->set_name("table");
  *f->mutable_circle()->mutable_center() = P(0, 0);
  f->mutable_circle()->set_radius_m(0.5);
  EXPECT_NE(errorOf(h).find("robot_start (0, 0) is inside furniture 'table'"), std::string::npos) << errorOf(h);
}

TEST(FloorPlan, SceneFileErrorsNameThePath) {
  const std::string path = ::testing::TempDir() + "/bad_home.json";
  writeFileAtomic(path, "{\"id\": \"x\", \"wallz\": []}");
  try {
    loadHome(path);
    FAIL() << "accepted an unknown field";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_home.json"), std::string::npos) << e.what();
  }
  writeFileAtomic(path, "{\"id\": \"x\", \"walls\": [{\"start\": {}, \"end\": {\"x_m\": 1}, \"thickness_m\": -1}]}");
  try {
    loadHome(path);
    FAIL() << "accepted a negative thickness";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_home.json: home 'x': walls[0].thickness_m is -1"),
              std::string::npos) << e.what();
  }
}

TEST(LaserScanner, RayCastingKnownAnswers) {
  pb::Home h = squareRoom();
  auto* f = h.add_furniture();
  f->set_name("pot");
  *f->mutable_circle()->mutable_center() = P(1, 0);
  f->mutable_circle()->set_radius_m(0.25);
  auto* b = h.add_furniture();
  b->set_name("box");
  b->mutable_box()->set_length_m(0.4);
  b->mutable_box()->set_width_m(0.4);
  *b->mutable_box()->mutable_center() = P(0, -1);
  b->mutable_box()->set_yaw_rad(M_PI / 4);  // a diamond: its corner points at the origin
  const FloorPlan plan(h);
  EXPECT_NEAR(plan.castRay_m({0, 0}, 0, 10), 0.75, 1e-9);            // the pot
  EXPECT_NEAR(plan.castRay_m({0, 0}, M_PI / 2, 10), 1.9, 1e-9);      // the wall's inner face
  EXPECT_NEAR(plan.castRay_m({0, 0}, M_PI, 10), 1.9, 1e-9);
  EXPECT_NEAR(plan.castRay_m({0, 0}, -M_PI / 2, 10), 1 - 0.2 * std::sqrt(2.0), 1e-9);  // diamond corner
  EXPECT_NEAR(plan.castRay_m({0, 0.5}, M_PI / 4, 10), 1.4 * std::sqrt(2.0), 1e-9);  // a corner of the room
  EXPECT_TRUE(std::isinf(plan.castRay_m({0, 0}, M_PI / 2, 1.5)));     // beyond the max range
  EXPECT_EQ(plan.castRay_m({1, 0}, 0, 10), 0);                         // from inside the pot

  LaserParams exact;
  exact.range_sigma_m = 0;
  exact.mount_forward_m = 0;
  LaserScanner laser(plan, exact, 1);
  EXPECT_EQ(laser.beamCount(), 361);  // 180 degrees at 0.5 degrees, both ends
  const auto scan = laser.scan({0, 0, M_PI / 2});
  EXPECT_NEAR(scan.angle_min_rad, -M_PI / 2, 1e-12);
  EXPECT_NEAR(scan.ranges_m[0], 0.75, 1e-9);    // right of the heading: the pot
  EXPECT_NEAR(scan.ranges_m[180], 1.9, 1e-9);   // ahead
  EXPECT_NEAR(scan.ranges_m[360], 1.9, 1e-9);   // left
  // The person's legs in front of the wall.
  const auto with_person = laser.scan({0, 0, M_PI / 2}, {{{0, 1}, 0.15}});
  EXPECT_NEAR(with_person.ranges_m[180], 0.85, 1e-9);

  LaserParams full = exact;
  full.field_of_view_rad = 2 * M_PI;
  full.angular_resolution_rad = M_PI / 180;
  EXPECT_EQ(LaserScanner(plan, full, 1).beamCount(), 360);

  // Range noise: unbiased with the configured spread.
  LaserParams noisy = exact;
  noisy.range_sigma_m = 0.01;
  LaserScanner n(plan, noisy, 7);
  double sum = 0, sum2 = 0;
  int count = 0;
  for (int k = 0; k < 50; ++k) {
    const auto s = n.scan({0, 0, M_PI / 2});
    for (int i = 170; i <= 190; ++i) {
      const double e = s.ranges_m[i] - plan.castRay_m({0, 0}, s.angle_min_rad + i * s.angle_increment_rad + M_PI / 2, 8);
      sum += e, sum2 += e * e, ++count;
    }
  }
  EXPECT_NEAR(sum / count, 0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / count), 0.01, 0.001);
}

TEST(DiffDriveBase, BumpStopAtTheWallNeverThrough) {
  const FloorPlan plan(squareRoom());
  BaseParams p;
  DiffDriveBase base(plan, {0, 0, 0}, p, 1);
  for (int i = 0; i < 1000; ++i) base.step(0.02, 0.7, 0);  // 20 s flat out at the wall x = 1.9
  EXPECT_TRUE(base.bumped());
  EXPECT_EQ(base.speed_mps(), 0);
  EXPECT_LT(base.truePose().x_m, 1.9 - p.radius_m);
  EXPECT_NEAR(base.truePose().x_m, 1.9 - p.radius_m, 0.005);
  EXPECT_GT(base.bumpCount(), 0);
  // It may back away, or turn on the spot and drive away.
  for (int i = 0; i < 25; ++i) base.step(0.02, -0.2, 0);
  EXPECT_FALSE(base.bumped());
  EXPECT_LT(base.truePose().x_m, 1.9 - p.radius_m - 0.02);
  for (int i = 0; i < 160; ++i) base.step(0.02, 0, 1.0);  // about half a turn
  EXPECT_FALSE(base.bumped());
  EXPECT_GT(std::abs(base.truePose().theta_rad), 2.0);
  for (int i = 0; i < 100; ++i) base.step(0.02, 0.5, 0);
  EXPECT_LT(base.truePose().x_m, 1.9 - p.radius_m - 0.1);
  // A huge step is cut into small ones: still no way through.
  DiffDriveBase fast(plan, {0, 0, 0}, p, 1);
  for (int i = 0; i < 10; ++i) fast.step(5.0, 0.7, 0);
  EXPECT_LT(fast.truePose().x_m, 1.9 - p.radius_m);
  EXPECT_TRUE(fast.bumped());
  // Furniture stops it too.
  pb::Home h = squareRoom();
  auto* f = h.add_furniture();
  f->set_name("pot");
  *f->mutable_circle()->mutable_center() = P(1, 0);
  f->mutable_circle()->set_radius_m(0.25);
  const FloorPlan with_pot(h);
  DiffDriveBase b2(with_pot, {-1, 0, 0}, p, 1);
  for (int i = 0; i < 500; ++i) b2.step(0.02, 0.5, 0);
  EXPECT_NEAR(b2.truePose().x_m, 1 - 0.25 - p.radius_m, 0.005);
}

TEST(DiffDriveBase, SpeedAndAccelerationLimits) {
  const FloorPlan plan(squareRoom());
  BaseParams p;
  DiffDriveBase base(plan, {-1.5, 0, 0}, p, 1);
  base.step(0.1, 5.0, 9.0);
  EXPECT_NEAR(base.speed_mps(), p.max_accel_mps2 * 0.1, 1e-12);
  EXPECT_NEAR(base.turnRate_radps(), p.max_turn_accel_radps2 * 0.1, 1e-12);
  for (int i = 0; i < 20; ++i) base.step(0.1, 5.0, 9.0);
  EXPECT_EQ(base.speed_mps(), p.max_speed_mps);
  EXPECT_EQ(base.turnRate_radps(), p.max_turn_rate_radps);
  EXPECT_THROW(DiffDriveBase(plan, {1.8, 0, 0}, p, 1), Error);  // the footprint touches the wall
}

// Encoders over 1 m stretches: with random slip only, the measured distance is unbiased and
// spreads as slip_sigma / sqrt(steps); a wheel radius error scales it by 1 / (1 + error).
TEST(DiffDriveBase, EncoderSlipStatistics) {
  pb::Home h;
  h.set_id("hall");
  addRoom(h, "hall", -1000, -10, 1000, 10);
  const FloorPlan plan(h);
  BaseParams p;
  p.left_radius_error = p.right_radius_error = 0;
  p.slip_sigma = 0.02;
  DiffDriveBase base(plan, {0, 0, 0}, p, 42);
  for (int i = 0; i < 100; ++i) base.step(0.02, 0.5, 0);  // reach speed: 1 cm per step
  const double m_per_tick = 2 * M_PI * p.wheel_radius_m / p.ticks_per_rev;
  std::vector<double> ratio;
  for (int seg = 0; seg < 300; ++seg) {
    const double x0 = base.truePose().x_m;
    const int32_t l0 = base.encoders().left_ticks;
    for (int i = 0; i < 100; ++i) base.step(0.02, 0.5, 0);
    ratio.push_back((base.encoders().left_ticks - l0) * m_per_tick / (base.truePose().x_m - x0));
  }
  double mean = 0, var = 0;
  for (double r : ratio) mean += r;
  mean /= ratio.size();
  for (double r : ratio) var += (r - mean) * (r - mean);
  const double sd = std::sqrt(var / (ratio.size() - 1));
  EXPECT_NEAR(mean, 1.0, 3 * 0.002 / std::sqrt(300.0) + 0.0003);  // 0.0003: one tick in a metre
  EXPECT_NEAR(sd, 0.02 / std::sqrt(100.0), 0.0004);

  p.slip_sigma = 0;
  p.left_radius_error = 0.01;
  DiffDriveBase big_wheel(plan, {0, 0, 0}, p, 1);
  for (int i = 0; i < 500; ++i) big_wheel.step(0.02, 0.5, 0);
  EXPECT_NEAR(big_wheel.encoders().left_ticks * m_per_tick / big_wheel.truePose().x_m, 1 / 1.01, 0.001);

  // Seeded: the same seed gives the same counts, another seed others.
  p = BaseParams{};
  DiffDriveBase a(plan, {0, 0, 0}, p, 5), b(plan, {0, 0, 0}, p, 5), c(plan, {0, 0, 0}, p, 6);
  for (int i = 0; i < 300; ++i) a.step(0.02, 0.5, 0.3), b.step(0.02, 0.5, 0.3), c.step(0.02, 0.5, 0.3);
  EXPECT_EQ(a.encoders().left_ticks, b.encoders().left_ticks);
  EXPECT_EQ(a.encoders().right_ticks, b.encoders().right_ticks);
  EXPECT_NE(a.encoders().left_ticks, c.encoders().left_ticks);
}

TEST(WalkingPerson, WalksTheRouteSaysDoorsAndRoomsWaitsForTheRobot) {
  const FloorPlan plan = loadHome(kDefaultHome);
  const auto& route = plan.route("three rooms");
  WalkingPerson person(route, PersonParams{});
  std::vector<Utterance> said;
  // The robot keeps right behind: the person never waits.
  double t = 0;
  Eigen::Vector2d previous = person.position_m();
  for (; !person.done() && t < 200; t += 0.02) {
    const auto u = person.step(0.02, person.position_m() - Eigen::Vector2d(0.5, 0));
    said.insert(said.end(), u.begin(), u.end());
    EXPECT_LE((person.position_m() - previous).norm(), 0.8 * 0.02 + 1e-9);
    previous = person.position_m();
  }
  ASSERT_TRUE(person.done());
  EXPECT_NEAR(person.walked_m() / t, 0.8, 0.01);
  std::vector<std::string> rooms;
  int doors = 0;
  for (const auto& u : said) {
    if (u.door) ++doors;
    if (!u.room.empty()) rooms.push_back(u.room);
  }
  EXPECT_EQ(doors, 4);
  EXPECT_EQ(rooms, (std::vector<std::string>{"living room", "corridor", "bedroom", "kitchen"}));
  for (const auto& u : said) {
    if (u.door) {
      EXPECT_LT(plan.clearance_m(u.position_m), 0.55);  // said in a doorway
    }
  }

  // A robot left far behind: the person stops and waits.
  WalkingPerson waiting(route, PersonParams{});
  for (int i = 0; i < 500; ++i) waiting.step(0.02, {-10, -10});
  EXPECT_LT(waiting.walked_m(), 0.1);
}

TEST(PersonTracker, SeesThePersonUnlessAWallIsBetween) {
  const FloorPlan plan = loadHome(kDefaultHome);
  PersonTracker tracker(plan, 3);
  const auto s = tracker.sight({3, 3, 0}, {4, 3});
  EXPECT_TRUE(s.seen);
  EXPECT_NEAR(s.range_m, 1.0, 0.15);
  EXPECT_NEAR(s.bearing_rad, 0.0, 0.1);
  EXPECT_FALSE(tracker.sight({3, 3, 0}, {3, 7}).seen);  // in the bedroom, behind two walls
}

}  // namespace
}  // namespace apprentice::sim::home
