#include "sim/human_hand/human_hand.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "host/grasp/features.h"
#include "host/grasp/grasp_type.h"
#include "sim/human_hand/glove_recording.h"

namespace apprentice::sim {
namespace {

Eigen::Vector3d pos(const hal::SensorPose& s) {
  return {s.position_m[0], s.position_m[1], s.position_m[2]};
}

TEST(HumanHandTest, EmulatesTheTenGraspTypesOfTheRecognizer) {
  EXPECT_EQ(emulatedGraspNames(), grasp::graspTypeNames());
}

TEST(HumanHandTest, UsersAreSeedsWithinHumanRanges) {
  const HumanUser a = HumanUser::fromSeed(3), b = HumanUser::fromSeed(3), c = HumanUser::fromSeed(4);
  EXPECT_EQ(a.hand_scale, b.hand_scale);
  EXPECT_NE(a.hand_scale, c.hand_scale);
  EXPECT_EQ(a.name(), "user3");
  for (uint64_t s = 1; s < 40; ++s) {
    const HumanUser u = HumanUser::fromSeed(s);
    EXPECT_GE(u.hand_scale, 0.85);
    EXPECT_LE(u.hand_scale, 1.15);
    const HumanGraspEmulator e(u, GloveNoise{});
    const GraspTrial t = e.perform("platform", 11);
    EXPECT_GE(t.duration_s, 0.6);
    EXPECT_LE(t.duration_s, 1.5);
  }
}

TEST(HumanHandTest, SamplesTheFourSensorsAt30Hz) {
  const HumanGraspEmulator e(HumanUser::fromSeed(1), GloveNoise{});
  const GraspTrial t = e.perform("power_sphere", 5);
  ASSERT_GE(t.frames.size(), 19u);  // 0.6 s
  ASSERT_LE(t.frames.size(), 46u);  // 1.5 s
  EXPECT_EQ(t.frames.size(), static_cast<size_t>(std::lround(t.duration_s * 30)) + 1);
  for (size_t i = 1; i < t.frames.size(); ++i)
    EXPECT_NEAR(static_cast<double>(t.frames[i].time_us - t.frames[i - 1].time_us), 1e6 / 30, 1.0);
  for (const auto& f : t.frames)
    for (const auto& s : f.sensor) {
      const double n = std::sqrt(s.quaternion[0] * s.quaternion[0] + s.quaternion[1] * s.quaternion[1] +
                                 s.quaternion[2] * s.quaternion[2] + s.quaternion[3] * s.quaternion[3]);
      EXPECT_NEAR(n, 1.0, 1e-9);
    }
  // Deterministic for a (user, trial) seed pair.
  const GraspTrial again = e.perform("power_sphere", 5);
  EXPECT_EQ(pos(again.frames.back().sensor[2]), pos(t.frames.back().sensor[2]));
  EXPECT_THROW(e.perform("fist", 1), std::invalid_argument);
}

TEST(HumanHandTest, SensorNoiseIsOneToTwoCentimetres) {
  const HumanUser u = HumanUser::fromSeed(2);
  GloveNoise none;
  none.common_sigma_m = none.sensor_sigma_m = none.position_jitter_m = none.orientation_sigma_rad = 0;
  const HumanGraspEmulator noisy(u, GloveNoise{}), clean(u, none);
  double sum = 0;
  int count = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const GraspTrial a = noisy.perform("medium_wrap", trial), b = clean.perform("medium_wrap", trial);
    ASSERT_EQ(a.frames.size(), b.frames.size());
    for (size_t i = 0; i < a.frames.size(); ++i)
      for (int s = 0; s < 4; ++s) {
        sum += (pos(a.frames[i].sensor[s]) - pos(b.frames[i].sensor[s])).norm();
        ++count;
      }
  }
  const double mean_error_m = sum / count;
  EXPECT_GT(mean_error_m, 0.01);
  EXPECT_LT(mean_error_m, 0.02);
}

TEST(HumanHandTest, AlikeGraspsStayAlikeInFingertipTerms) {
  // Power sphere, precision disc and four-finger-thumb end in nearby fingertip postures
  // (thesis 4.3.6.3): the disc's and the four-finger-thumb's nearest other type is one of the
  // three, and the three are closer to each other than grasp types are on average.
  const double size_m[10] = {0.08, 0.03, 0.045, 0.05, 0.02, 0.05, 0.04, 0.075, 0.08, 0.2};
  const int sphere = grasp::graspTypeIndex("power_sphere"),
            disc = grasp::graspTypeIndex("precision_disc"),
            fft = grasp::graspTypeIndex("four_finger_thumb");
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const HumanUser u = HumanUser::fromSeed(seed);
    const HumanGraspEmulator e(u, GloveNoise{});
    std::vector<FingertipPositions> p;
    for (int g = 0; g < 10; ++g) p.push_back(fingertips(u.geometry, e.finalPosture(g, size_m[g])));
    auto d = [&](int i, int j) {
      return ((p[i].thumb_m - p[j].thumb_m).norm() + (p[i].index_m - p[j].index_m).norm() +
              (p[i].little_m - p[j].little_m).norm()) / 3;
    };
    double mean = 0;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) mean += i == j ? 0 : d(i, j) / 90;
    auto nearest = [&](int i) {
      int best = -1;
      for (int j = 0; j < 10; ++j)
        if (j != i && (best < 0 || d(i, j) < d(i, best))) best = j;
      return best;
    };
    EXPECT_TRUE(nearest(disc) == fft || nearest(disc) == sphere) << seed;
    EXPECT_TRUE(nearest(fft) == disc || nearest(fft) == sphere) << seed;
    EXPECT_LT(std::max({d(sphere, disc), d(sphere, fft), d(disc, fft)}), mean) << seed;
    // ... while a flat hand is far from all of them.
    EXPECT_GT(d(grasp::graspTypeIndex("platform"), disc), mean) << seed;
  }
}

TEST(HumanHandTest, HandOpensBeforeItCloses) {
  // Prepare, approach, close (4.3.4): thumb-index aperture is widest mid-grasp for a wrap.
  GloveNoise none;
  none.common_sigma_m = none.sensor_sigma_m = none.position_jitter_m = none.orientation_sigma_rad = 0;
  const HumanGraspEmulator e(HumanUser::fromSeed(5), none);
  const auto rec = toRecording(e.perform("small_diameter", 2), "u");
  const Eigen::MatrixXd f = grasp::fingertipFeatureSequence(rec);
  auto aperture = [&](int t) { return (f.row(t).segment<3>(0) - f.row(t).segment<3>(3)).norm(); };
  const int n = static_cast<int>(f.rows());
  double widest = 0;
  for (int t = 0; t < n; ++t) widest = std::max(widest, aperture(t));
  EXPECT_GT(widest, aperture(n - 1) + 0.02);
  EXPECT_GT(widest, aperture(0) + 0.005);
  // The hand ends at the object: it moved at least 20 cm.
  EXPECT_GT((pos(e.perform("small_diameter", 2).frames.front().sensor[0]) -
             pos(e.perform("small_diameter", 2).frames.back().sensor[0])).norm(), 0.2);
}

}  // namespace
}  // namespace apprentice::sim
