// Segmenting a whole demonstration's glove stream into handlings: a simulated person moves
// three objects (sim/person); the closures and releases found in the noisy 30 Hz stream must
// match the person's own account, and a stream in which the hand never closes gives none.
#include "host/grasp/handling_segmentation.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "common/error.h"
#include "sim/person/demonstrating_person.h"
#include "sim/robot/sim_world.h"
#include "tests/sim/test_objects.h"

namespace apprentice::grasp {
namespace {

sim::Scene scene() {
  using sim::SceneObject;
  sim::Scene s = sim::defaultScene();
  *s.add_objects() = sim::testing::restingObject("box", SceneObject::SHAPE_BOX, -0.50, -0.30, 0.05, 0.05, 0.07, 0.2);
  *s.add_objects() = sim::testing::restingObject("block", SceneObject::SHAPE_BOX, -0.55, 0.15, 0.06, 0.06, 0.06, 0.3);
  *s.add_objects() = sim::testing::restingObject("can", SceneObject::SHAPE_CYLINDER, -0.40, 0.15, 0.066, 0, 0.12, 0.35);
  return s;
}

/// The glove stream of a person's demonstration: 30 Hz, white noise of sigma_m per axis on
/// every sensor. (The demonstrating person's glove on the board has a tracker's error
/// instead, sim/glove/tracker_noise.h; tests/teaching records demonstrations with it.)
GloveRecording glove(const sim::DemonstratingPerson& person_in, double sigma_m, uint64_t seed) {
  sim::DemonstratingPerson person = person_in;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  GloveRecording r;
  r.set_rate_hz(30);
  for (int i = 0;; ++i) {
    const double t = i / 30.0;
    hal::SensorPose p[hal::kGloveSensors];
    const bool more = person.poseAt(t, p);
    link::GloveSample* f = r.add_frames();
    f->set_time_us(uint64_t(std::llround(t * 1e6)));
    for (const hal::SensorPose& s : p) {
      link::Pose* q = f->add_sensors();
      q->set_x_m(s.position_m[0] + noise(rng));
      q->set_y_m(s.position_m[1] + noise(rng));
      q->set_z_m(s.position_m[2] + noise(rng));
      q->set_qw(s.quaternion[0]);
      q->set_qx(s.quaternion[1]);
      q->set_qy(s.quaternion[2]);
      q->set_qz(s.quaternion[3]);
    }
    if (!more) break;
  }
  return r;
}

sim::DemonstratingPerson person(uint64_t seed) {
  const sim::Scene s = sim::validateScene(scene());
  sim::SimWorld world;
  world.loadScene(s);
  return sim::DemonstratingPerson(s, world.objectPoses(),
                                  {{"box", -0.62, -0.12, 30.0, ""}, {"can", -0.30, -0.05, 0.0, ""},
                                   {"block", -0.40, 0.10, -20.0, ""}},
                                  seed);
}

TEST(HandlingSegmentation, FindsEveryGraspAndReleaseOfADemonstration) {
  for (uint64_t seed : {1, 2, 3}) {
    for (double sigma : {0.002, 0.005}) {
      const sim::DemonstratingPerson p = person(seed);
      const GloveRecording rec = glove(p, sigma, seed);
      const std::vector<Handling> h = segmentHandlings(rec);
      ASSERT_EQ(h.size(), p.moveCount()) << "seed " << seed << ", noise " << sigma;
      for (size_t i = 0; i < h.size(); ++i) {
        // The person's account marks the end of the closing and the start of the opening,
        // each of which takes 0.3-0.6 s; the segmenter marks the hand 35 % of the way closed
        // and 65 % of the way open again (measured: up to 0.28 s early, 0.34 s late).
        EXPECT_NEAR(h[i].close_us * 1e-6, p.graspClosedTime_s(i), 0.45) << "seed " << seed << " move " << i;
        EXPECT_NEAR(h[i].open_us * 1e-6, p.releaseTime_s(i), 0.5) << "seed " << seed << " move " << i;
        EXPECT_GT(h[i].open_us * 1e-6, p.releaseTime_s(i)) << "open before the release began";
        const GloveRecording g = graspOf(rec, h[i]);
        EXPECT_GE(g.frames_size(), 15);
        EXPECT_EQ(g.frames(g.frames_size() - 1).time_us(), h[i].close_us);
      }
    }
  }
}

/// A glove stream from keyframes of the hand's closure (mean fingertip distance from the back
/// of the hand) and the back of the hand's height, linear between them, 30 Hz, 1 mm noise.
struct HandKey {
  double t_s, closure_m, z_m;
};
GloveRecording handStream(const std::vector<HandKey>& keys, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.001);
  GloveRecording r;
  r.set_rate_hz(30);
  size_t k = 0;
  for (int i = 0; i / 30.0 <= keys.back().t_s; ++i) {
    const double t = i / 30.0;
    while (k + 2 < keys.size() && keys[k + 1].t_s <= t) ++k;
    const HandKey& a = keys[k];
    const HandKey& b = keys[k + 1];
    const double u = std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0);
    const double c = a.closure_m + u * (b.closure_m - a.closure_m), z = a.z_m + u * (b.z_m - a.z_m);
    link::GloveSample* f = r.add_frames();
    f->set_time_us(uint64_t(std::llround(t * 1e6)));
    const double tips[4][3] = {{0, 0, 0}, {c, 0, 0}, {0, c, 0}, {0, 0, -c}};
    for (const auto& d : tips) {
      link::Pose* q = f->add_sensors();
      q->set_x_m(-0.6 + d[0] + noise(rng));
      q->set_y_m(d[1] + noise(rng));
      q->set_z_m(z + d[2] + noise(rng));
      q->set_qw(1);
    }
  }
  return r;
}

TEST(HandlingSegmentation, AHandRestingOrOpeningSlowlyDoesNotJoinTwoHandlings) {
  constexpr double kOpen = 0.145, kClosed = 0.120;
  const GloveRecording rec = handStream(
      {{0.0, kOpen, 0.15},
       // The first object: closed at 10 cm, carried, released where it closed.
       {1.0, kOpen, 0.10}, {1.4, kClosed, 0.10}, {2.0, kClosed, 0.25}, {3.0, kClosed, 0.25},
       {3.6, kClosed, 0.10}, {4.0, kOpen, 0.10},
       // The relaxed hand at rest, low, a second after the release: it curls for half a
       // second and opens as it lifts.
       {5.0, kOpen, 0.07}, {5.2, kClosed, 0.07}, {5.7, kClosed, 0.07}, {6.1, kOpen, 0.16},
       // The second object: closed at 12 cm; the hand opens slowly, just short of the open
       // level while it begins its retreat, and counts as open only at 18 cm.
       {6.8, kOpen, 0.12}, {7.2, kClosed, 0.12}, {7.8, kClosed, 0.26}, {8.8, kClosed, 0.26},
       {9.4, kClosed, 0.12}, {9.7, 0.135, 0.12}, {10.4, 0.135, 0.18}, {10.6, kOpen, 0.19},
       // The third object, after two seconds open.
       {12.6, kOpen, 0.11}, {13.0, kClosed, 0.11}, {13.6, kClosed, 0.25}, {14.6, kClosed, 0.25},
       {15.2, kClosed, 0.11}, {15.6, kOpen, 0.11}, {17.0, kOpen, 0.20}},
      7);
  const std::vector<Handling> h = segmentHandlings(rec);
  ASSERT_EQ(h.size(), 3u);
  const double closed[3] = {1.4, 7.2, 13.0}, opened[3] = {3.6, 9.4, 15.2};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(h[i].close_us * 1e-6, closed[i], 0.4) << i;
    EXPECT_GT(h[i].open_us * 1e-6, opened[i]) << i;
    EXPECT_LT(h[i].open_us * 1e-6, opened[i] + 1.4) << i;
  }
  // The hand at rest curled for longer than min_hold, between two holds: it neither lifts
  // nor lowers while closed, so it holds nothing.
  const GloveRecording rest = handStream(
      {{0.0, kOpen, 0.15}, {1.0, kOpen, 0.10}, {1.4, kClosed, 0.10}, {2.0, kClosed, 0.25}, {3.0, kClosed, 0.25},
       {3.6, kClosed, 0.10}, {4.0, kOpen, 0.10}, {5.0, kOpen, 0.05}, {5.2, kClosed, 0.05}, {6.6, kClosed, 0.06},
       {7.0, kOpen, 0.16}, {8.0, kOpen, 0.11}, {8.4, kClosed, 0.11}, {9.0, kClosed, 0.25}, {10.0, kClosed, 0.25},
       {10.6, kClosed, 0.11}, {11.0, kOpen, 0.11}, {12.0, kOpen, 0.20}},
      9);
  const std::vector<Handling> two = segmentHandlings(rest);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_NEAR(two[0].open_us * 1e-6, 3.8, 0.4);
  EXPECT_NEAR(two[1].close_us * 1e-6, 8.4, 0.4);
  // The same, the hand closing on the next object soon after it lifted off (0.9 s open): the
  // handling begins where the hand closed on the object, and ends where it let go of it.
  const GloveRecording soon = handStream(
      {{0.0, kOpen, 0.15}, {1.0, kOpen, 0.10}, {1.4, kClosed, 0.10}, {2.0, kClosed, 0.25}, {3.0, kClosed, 0.25},
       {3.6, kClosed, 0.10}, {4.0, kOpen, 0.10}, {5.0, kOpen, 0.05}, {5.2, kClosed, 0.05}, {6.6, kClosed, 0.06},
       {6.8, kOpen, 0.10}, {7.5, kOpen, 0.09}, {7.7, kClosed, 0.09}, {8.3, kClosed, 0.25}, {9.3, kClosed, 0.25},
       {9.9, kClosed, 0.10}, {10.3, kOpen, 0.10}, {11.3, kOpen, 0.11}, {11.7, kClosed, 0.11}, {12.3, kClosed, 0.25},
       {13.3, kClosed, 0.25}, {13.9, kClosed, 0.11}, {14.3, kOpen, 0.11}, {15.0, kOpen, 0.20}},
      10);
  const std::vector<Handling> three = segmentHandlings(soon);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_NEAR(three[1].close_us * 1e-6, 7.7, 0.4);
  EXPECT_NEAR(three[1].open_us * 1e-6, 10.1, 0.4);
  EXPECT_NEAR(three[2].close_us * 1e-6, 11.7, 0.4);
  // A hold whose fingers shift high in the air for longer than min_open, then close again
  // and carry on: one handling.
  const GloveRecording shift = handStream(
      {{0.0, kOpen, 0.15}, {1.0, kOpen, 0.10}, {1.4, kClosed, 0.10}, {2.0, kClosed, 0.25}, {2.6, kClosed, 0.25},
       {2.8, kOpen, 0.25}, {4.0, kOpen, 0.25}, {4.2, kClosed, 0.25}, {5.0, kClosed, 0.25}, {5.6, kClosed, 0.10},
       {6.0, kOpen, 0.10}, {7.0, kOpen, 0.20}},
      8);
  const std::vector<Handling> one = segmentHandlings(shift);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_NEAR(one[0].close_us * 1e-6, 1.4, 0.4);
  EXPECT_GT(one[0].open_us * 1e-6, 5.6);
}

TEST(HandlingSegmentation, AHandThatNeverClosesHandlesNothing) {
  GloveRecording rec;
  rec.set_rate_hz(30);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (int i = 0; i < 300; ++i) {
    link::GloveSample* f = rec.add_frames();
    f->set_time_us(uint64_t(i) * 33333);
    const double x = -0.5 + 0.1 * std::sin(i / 30.0);  // the hand wanders, fingers stay open
    for (double dx : {0.0, 0.09, 0.12, 0.10}) {
      link::Pose* q = f->add_sensors();
      q->set_x_m(x + dx + noise(rng));
      q->set_y_m(noise(rng));
      q->set_z_m(0.3 + noise(rng));
      q->set_qw(1);
    }
  }
  EXPECT_TRUE(segmentHandlings(rec).empty());
  GloveRecording bad = rec;
  bad.mutable_frames(3)->mutable_sensors()->RemoveLast();
  EXPECT_THROW(segmentHandlings(bad), Error);
  bad = rec;
  bad.set_rate_hz(0);
  EXPECT_THROW(segmentHandlings(bad), Error);
}

}  // namespace
}  // namespace apprentice::grasp
