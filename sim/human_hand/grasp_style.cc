#include "sim/human_hand/grasp_style.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "sim/human_hand/human_hand.h"

namespace apprentice::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Types whose own posture tucks the little finger away (it can join instead), and the one
// whose hand comes from below and stays flat (no other approach).
bool tucksLittle(const std::string& g) { return g == "light_tool" || g == "three_finger_thumb"; }
bool fromBelow(const std::string& g) { return g == "platform"; }

const char* speedName(SpeedProfile s) {
  switch (s) {
    case SpeedProfile::kMinimumJerk: return "minimum jerk";
    case SpeedProfile::kFastReachSlowClosure: return "fast reach, slow closure";
    case SpeedProfile::kHesitation: return "hesitation";
    case SpeedProfile::kSkewedReach: return "skewed reach";
  }
  return "?";
}

const char* littleName(LittleFinger l) {
  switch (l) {
    case LittleFinger::kAsTheType: return "as the type";
    case LittleFinger::kTucked: return "tucked";
    case LittleFinger::kTrailing: return "trailing";
    case LittleFinger::kJoining: return "joining";
  }
  return "?";
}

GraspStyle drawStyle(const std::string& grasp, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  GraspStyle s;
  // Thumb placement: further round or further out of the palm, more or less curled.
  s.thumb_radial_rad = 10.0 * kDeg * n(rng);
  s.thumb_palmar_rad = 10.0 * kDeg * n(rng);
  s.thumb_flexion_scale = 0.7 + 0.6 * u(rng);
  // Which fingers take part.
  const int little = static_cast<int>(rng() % 3);
  if (tucksLittle(grasp))
    s.little = little == 0 ? LittleFinger::kAsTheType : LittleFinger::kJoining;
  else
    s.little = little == 0 ? LittleFinger::kAsTheType : little == 1 ? LittleFinger::kTucked : LittleFinger::kTrailing;
  s.little_amount = s.little == LittleFinger::kAsTheType ? 0.0 : 0.35 + 0.35 * u(rng);
  // Approach: the type's own direction or turned by 25-50 degrees, and the wrist's roll.
  const bool turned = !fromBelow(grasp) && rng() % 2 == 1;
  s.approach_turn_rad = turned ? (25.0 + 25.0 * u(rng)) * kDeg : 0.0;
  s.wrist_pitch_rad = (turned ? 0.4 * s.approach_turn_rad : 0.0) + 5.0 * kDeg * n(rng);
  s.wrist_roll_rad = 15.0 * kDeg * n(rng);
  // Speed profile.
  s.speed = static_cast<SpeedProfile>(rng() % 4);
  s.hesitation_phase = 0.25 + 0.25 * u(rng);
  s.hesitation_s = 0.12 + 0.18 * u(rng);
  return s;
}

}  // namespace

std::string GraspStyle::describe() const {
  char b[256];
  std::snprintf(b, sizeof b,
                "thumb %+.0f/%+.0f deg x%.2f, little %s %.2f, approach turned %.0f deg, wrist "
                "pitch %+.0f roll %+.0f deg, %s",
                thumb_radial_rad / kDeg, thumb_palmar_rad / kDeg, thumb_flexion_scale, littleName(little),
                little_amount, approach_turn_rad / kDeg, wrist_pitch_rad / kDeg, wrist_roll_rad / kDeg,
                speedName(speed));
  return b;
}

void StyleConfig::validate() const {
  if (ways_per_grasp < 1) throw std::invalid_argument("style configuration: ways per grasp must be >= 1");
  if (!(time_jitter_s >= 0 && time_jitter_s < 0.02))
    throw std::invalid_argument("style configuration: time jitter must be in [0, 0.02) s");
  if (!(drop_probability >= 0 && drop_probability <= 0.2))
    throw std::invalid_argument("style configuration: drop probability must be in [0, 0.2]");
  if (!(sensor_noise_min > 0 && sensor_noise_max >= sensor_noise_min && sensor_noise_max <= 5))
    throw std::invalid_argument("style configuration: sensor noise scales need 0 < min <= max <= 5");
}

std::vector<std::vector<GraspStyle>> styleCatalog(const StyleConfig& config) {
  config.validate();
  std::mt19937_64 rng(config.style_seed * 0xBF58476D1CE4E5B9ull + 0x3C6EF372FE94F82Bull);
  std::vector<std::vector<GraspStyle>> catalog;
  for (const auto& g : emulatedGraspNames()) {
    std::vector<GraspStyle> ways;
    for (int w = 0; w < config.ways_per_grasp; ++w) ways.push_back(drawStyle(g, rng));
    catalog.push_back(std::move(ways));
  }
  return catalog;
}

HumanUser HumanUser::fromSeed(uint64_t seed, const StyleConfig& config) {
  HumanUser h = fromSeed(seed);
  const auto catalog = styleCatalog(config);
  std::mt19937_64 rng((seed + 0x632BE59BD9B4E019ull) * 0x94D049BB133111EBull ^ config.style_seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& ways : catalog) h.grasp_styles.push_back(ways[rng() % ways.size()]);
  for (double& s : h.sensor_noise_scale)
    s = config.sensor_noise_min + (config.sensor_noise_max - config.sensor_noise_min) * u(rng);
  h.timing.time_jitter_s = config.time_jitter_s;
  h.timing.drop_probability = config.drop_probability;
  return h;
}

}  // namespace apprentice::sim
