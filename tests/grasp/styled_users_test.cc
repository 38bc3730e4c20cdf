// Styled emulated users (sim/human_hand/grasp_style.h): the ways of performing a grasp differ
// measurably, every sensor has its own noise, and the samples' time stamps jitter and say
// when each sample was taken.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sim/human_hand/glove_recording.h"
#include "sim/human_hand/human_hand.h"

namespace apprentice::sim {
namespace {

Eigen::Vector3d pos(const hal::GloveReading& r, int s) {
  return {r.sensor[s].position_m[0], r.sensor[s].position_m[1], r.sensor[s].position_m[2]};
}

GloveNoise noNoise() {
  GloveNoise n;
  n.common_sigma_m = n.sensor_sigma_m = n.position_jitter_m = n.orientation_sigma_rad = 0;
  return n;
}

// A styled user with every grasp performed `way`, no time jitter and no lost samples.
HumanUser withWay(uint64_t seed, const GraspStyle& way) {
  HumanUser u = HumanUser::fromSeed(seed, StyleConfig{});
  for (auto& g : u.grasp_styles) g = way;
  u.timing = SampleTiming{};
  return u;
}

// Fingertip k (1 thumb, 2 index, 3 little) in the hand frame at the last frame (eq. 4.1).
Eigen::Vector3d finalTip(const GraspTrial& t, int k) {
  const auto& q = t.frames.back().sensor[0].quaternion;
  const Eigen::Quaterniond hand(q[0], q[1], q[2], q[3]);
  return hand.conjugate() * (pos(t.frames.back(), k) - pos(t.frames.back(), 0));
}

int indexOf(const std::string& grasp) {
  const auto& n = emulatedGraspNames();
  return static_cast<int>(std::find(n.begin(), n.end(), grasp) - n.begin());
}

TEST(StyledUsersTest, TwoWaysOfOneGraspGiveDifferentFingertipTrajectories) {
  GraspStyle tucked;  // the little finger tucked away, the thumb further round
  tucked.little = LittleFinger::kTucked;
  tucked.little_amount = 0.6;
  tucked.thumb_radial_rad = 15 * M_PI / 180;
  const HumanGraspEmulator plain(withWay(3, GraspStyle{}), noNoise()), other(withWay(3, tucked), noNoise());
  double between = 0, within = 0, thumb = 0;
  const int trials = 8;
  for (int n = 0; n < trials; ++n) {
    const uint64_t seed = trialSeed(indexOf("power_sphere"), n);
    const GraspTrial a = plain.perform("power_sphere", seed), b = other.perform("power_sphere", seed);
    const GraspTrial a2 = plain.perform("power_sphere", trialSeed(indexOf("power_sphere"), n + trials));
    between += (finalTip(a, 3) - finalTip(b, 3)).norm() / trials;
    within += (finalTip(a, 3) - finalTip(a2, 3)).norm() / trials;
    thumb += (finalTip(a, 1) - finalTip(b, 1)).norm() / trials;
  }
  // The little fingertip moves by centimetres between the two ways, several times the spread
  // of one way over trials; the thumb moves too.
  EXPECT_GT(between, 0.02);
  EXPECT_GT(between, 3 * within);
  EXPECT_GT(thumb, 0.008);
}

TEST(StyledUsersTest, SpeedProfilesChangeWhenTheHandArrives) {
  GraspStyle fast;
  fast.speed = SpeedProfile::kFastReachSlowClosure;
  GraspStyle hesitant;
  hesitant.speed = SpeedProfile::kHesitation;
  hesitant.hesitation_s = 0.25;
  const HumanGraspEmulator plain(withWay(4, GraspStyle{}), noNoise()), quick(withWay(4, fast), noNoise()),
      slow(withWay(4, hesitant), noNoise());
  // The fraction of the grasp after which the back of the hand stays within 1 cm of its end.
  const auto arrival = [](const GraspTrial& t) {
    size_t i = t.frames.size() - 1;
    while (i > 0 && (pos(t.frames[i - 1], 0) - pos(t.frames.back(), 0)).norm() < 0.01) --i;
    return static_cast<double>(i) / static_cast<double>(t.frames.size() - 1);
  };
  for (int n = 0; n < 5; ++n) {
    const uint64_t seed = trialSeed(indexOf("medium_wrap"), n);
    const GraspTrial a = plain.perform("medium_wrap", seed), b = quick.perform("medium_wrap", seed),
                     c = slow.perform("medium_wrap", seed);
    EXPECT_LT(arrival(b) + 0.1, arrival(a)) << n;
    // A hesitation lasts longer: 0.25 s more, 7 or 8 more samples.
    EXPECT_NEAR(static_cast<double>(c.frames.size()) - static_cast<double>(a.frames.size()), 7.5, 1.0) << n;
  }
}

TEST(StyledUsersTest, UsersOfAConfigurationTakeDifferentWays) {
  const StyleConfig config;
  const auto catalog = styleCatalog(config);
  ASSERT_EQ(catalog.size(), emulatedGraspNames().size());
  for (const auto& ways : catalog) ASSERT_EQ(ways.size(), 3u);
  // Over twenty users every type is performed more than one way.
  std::vector<std::set<std::string>> seen(catalog.size());
  for (uint64_t s = 1; s <= 20; ++s) {
    const HumanUser u = HumanUser::fromSeed(s, config);
    ASSERT_EQ(u.grasp_styles.size(), catalog.size());
    for (size_t g = 0; g < catalog.size(); ++g) seen[g].insert(u.grasp_styles[g].describe());
  }
  for (size_t g = 0; g < seen.size(); ++g) EXPECT_GE(seen[g].size(), 2u) << emulatedGraspNames()[g];
  // Another configuration is another catalog.
  StyleConfig other;
  other.style_seed = 2;
  EXPECT_NE(styleCatalog(other)[0][0].describe(), catalog[0][0].describe());
  // The unstyled user of a seed is the styled one's offsets without the ways.
  EXPECT_TRUE(HumanUser::fromSeed(5).grasp_styles.empty());
  EXPECT_EQ(HumanUser::fromSeed(5).hand_scale, HumanUser::fromSeed(5, config).hand_scale);
  StyleConfig bad;
  bad.ways_per_grasp = 0;
  EXPECT_THROW(styleCatalog(bad), std::invalid_argument);
}

TEST(StyledUsersTest, EverySensorHasItsOwnNoise) {
  HumanUser u = HumanUser::fromSeed(6, StyleConfig{});
  u.timing = SampleTiming{};
  u.sensor_noise_scale = {1.0, 0.5, 1.0, 2.0};
  GloveNoise own = noNoise();  // only the per-sensor parts
  own.sensor_sigma_m = 0.004;
  own.position_jitter_m = 0.0015;
  const HumanGraspEmulator noisy(u, own), clean(u, noNoise());
  double sq[4] = {0, 0, 0, 0}, cross = 0;
  int count = 0;
  for (int n = 0; n < 60; ++n) {
    const GraspTrial a = noisy.perform("large_diameter", 100 + n), b = clean.perform("large_diameter", 100 + n);
    ASSERT_EQ(a.frames.size(), b.frames.size());
    for (size_t i = 0; i < a.frames.size(); ++i) {
      Eigen::Vector3d e[4];
      for (int k = 0; k < 4; ++k) {
        e[k] = pos(a.frames[i], k) - pos(b.frames[i], k);
        sq[k] += e[k].squaredNorm();
      }
      cross += e[2].dot(e[3]);
      ++count;
    }
  }
  const double rms1 = std::sqrt(sq[1] / count), rms3 = std::sqrt(sq[3] / count);
  EXPECT_NEAR(rms3 / rms1, 4.0, 1.2);  // the noise levels' ratio
  // Index and little errors are independent: their correlation is near 0.
  EXPECT_LT(std::abs(cross) / std::sqrt(sq[2] * sq[3]), 0.2);
}

TEST(StyledUsersTest, TimeStampsJitterAndSayWhenEachSampleWasTaken) {
  const HumanUser styled = HumanUser::fromSeed(8, StyleConfig{});
  HumanUser even = styled;  // the same person and ways, sampled on the 30 Hz grid
  even.timing = SampleTiming{};
  const HumanGraspEmulator a(styled, noNoise()), b(even, noNoise());
  const double period_us = 1e6 / hal::kGloveRateHz;
  double interval_sq = 0, by_time = 0, by_index = 0;
  int intervals = 0, lost = 0, compared = 0;
  for (int n = 0; n < 20; ++n) {
    const GraspTrial j = a.perform("small_diameter", 200 + n), g = b.perform("small_diameter", 200 + n);
    ASSERT_EQ(j.frames.front().time_us, 0u);
    for (size_t i = 1; i < j.frames.size(); ++i) {
      ASSERT_GT(j.frames[i].time_us, j.frames[i - 1].time_us);
      const double d = static_cast<double>(j.frames[i].time_us - j.frames[i - 1].time_us);
      const double periods = std::round(d / period_us);
      lost += static_cast<int>(periods) - 1;
      interval_sq += (d - periods * period_us) * (d - periods * period_us);
      ++intervals;
    }
    // Each jittered sample is the motion at its time stamp: interpolating the evenly sampled
    // trial there gives it back; taking the even trial's sample of the same index does not.
    for (size_t i = 0; i < j.frames.size(); ++i) {
      const double t = static_cast<double>(j.frames[i].time_us) / period_us;
      const size_t k = std::min(static_cast<size_t>(t), g.frames.size() - 2);
      const double w = t - static_cast<double>(k);
      const Eigen::Vector3d at = (1 - w) * pos(g.frames[k], 0) + w * pos(g.frames[k + 1], 0);
      by_time += (pos(j.frames[i], 0) - at).norm();
      by_index += (pos(j.frames[i], 0) - pos(g.frames[std::min(i, g.frames.size() - 1)], 0)).norm();
      ++compared;
    }
  }
  const double jitter_us = std::sqrt(interval_sq / intervals);
  EXPECT_GT(jitter_us, 3000);  // two instants of 4 ms each: about 5.7 ms per interval
  EXPECT_LT(jitter_us, 8000);
  EXPECT_GT(lost, 0);  // 3% of the samples
  EXPECT_LT(lost, intervals / 10);
  EXPECT_LT(by_time / compared, 0.002);
  EXPECT_GT(by_index / compared, 5 * by_time / compared);
}

}  // namespace
}  // namespace apprentice::sim
