// Styles of grasping for the human grasp emulator: people differ not only by offsets from one
// prior but by how they perform a grasp type. Under a style configuration each grasp type has
// a few ways of being performed (a catalog drawn from the configuration's seed), and every
// user takes one of them per type: where the thumb goes, whether the little finger is tucked
// away, trails or joins, the direction the hand comes in from and the wrist's roll, and the
// speed profile (minimum jerk, a fast reach and a slow closure, a hesitation, a skewed reach).
// Styled users also have their own noise level per sensor, and their glove samples arrive
// with time-stamp jitter and the occasional lost sample.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace apprentice::sim {

/// How the arm and the fingers move over time.
enum class SpeedProfile {
  kMinimumJerk,           ///< the unstyled emulator's profile
  kFastReachSlowClosure,  ///< the hand arrives early and closes over almost half the grasp
  kHesitation,            ///< the reach slows almost to a stop for a moment, then goes on
  kSkewedReach,           ///< the reach's peak speed early, then a long slow-down
};

/// What the little finger does compared with the grasp type's own posture.
enum class LittleFinger {
  kAsTheType,  ///< as the type's posture
  kTucked,     ///< curled away into the palm, off the object
  kTrailing,   ///< less flexed and spread away, loosely off the object
  kJoining,    ///< follows the index finger (for types where the type tucks it)
};

/// One way of performing a grasp type.
struct GraspStyle {
  double thumb_radial_rad = 0;     ///< added to the thumb's radial CMC angle
  double thumb_palmar_rad = 0;     ///< added to the thumb's palmar CMC angle
  double thumb_flexion_scale = 1;  ///< the thumb's MCP and IP flexion times this
  LittleFinger little = LittleFinger::kAsTheType;
  double little_amount = 0;        ///< how far (0..1) the little finger goes that way
  /// The direction the hand comes in from, turned from the type's own: towards from above
  /// for grasps from the side, towards from the side for grasps from above (rad).
  double approach_turn_rad = 0;
  double wrist_pitch_rad = 0;      ///< added to the final wrist pitch
  double wrist_roll_rad = 0;       ///< added to the final wrist roll
  SpeedProfile speed = SpeedProfile::kMinimumJerk;
  double hesitation_phase = 0.35;  ///< kHesitation: where in the motion the hand slows (0..1)
  double hesitation_s = 0.2;       ///< kHesitation: how long the slow-down lasts (s)
  /// A short description, e.g. "thumb +8/-3 deg, little tucked 0.5, from above 35 deg, hesitation".
  std::string describe() const;
};

/// A style configuration: the catalog of ways and how the styled glove samples.
struct StyleConfig {
  uint64_t style_seed = 1;        ///< draws the catalog of ways (and, with the user's seed, each user's pick)
  int ways_per_grasp = 3;         ///< ways to perform each type (>= 1)
  double time_jitter_s = 0.004;   ///< std of each sample instant around its nominal 1/30 s grid
  double drop_probability = 0.03; ///< chance that a sample (not the first or the last) is lost
  double sensor_noise_min = 0.6;  ///< each sensor's own noise level, per user, drawn from
  double sensor_noise_max = 1.8;  ///< [min, max] times the tracker's per-sensor noise
  /// Throws std::invalid_argument naming a value out of range.
  void validate() const;
};

/// How a styled user's glove samples: per-sensor noise scale, time-stamp jitter, lost samples.
struct SampleTiming {
  double time_jitter_s = 0;     ///< std of a sample instant around the grid (clamped to 0.35 periods)
  double drop_probability = 0;  ///< chance that a sample is lost
};

/// The ways of performing each grasp type (emulatedGraspNames() order) under config: for each
/// type config.ways_per_grasp styles, drawn from config.style_seed.
std::vector<std::vector<GraspStyle>> styleCatalog(const StyleConfig& config);

}  // namespace apprentice::sim
