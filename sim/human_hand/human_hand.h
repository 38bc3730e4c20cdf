// Kinematic human grasp emulator (thesis 4.3.4, 4.3.6): a human hand and arm wearing the data
// glove of 4.1.1 performs the ten Cutkosky grasp types of fig. 4.15 on objects of different
// sizes, in the three phases of 4.3.4 (prepare, approach, hand closure), and the glove's four
// sensors (back of hand, thumb, index and little fingertip) are sampled at 30 Hz with
// magnetic-tracker noise of 1-2 cm.
//
// A user is a seed: it fixes hand size (+-15%), finger proportions, finger spread, a personal
// style per grasp (joint-angle offsets, how wide the four-finger-thumb grasp is taken), wrist
// orientation, speed (0.6-1.5 s per grasp) and phase timing. Grasps that are alike in
// fingertip terms for real hands (power sphere, precision disc, four-finger-thumb) are alike
// here: they differ by a few degrees of finger spread and flexion only.
//
// A styled user (HumanUser::fromSeed(seed, StyleConfig), grasp_style.h) is the same person
// who also performs each type in one of several ways, has their own noise level per sensor,
// and whose samples are taken with time-stamp jitter and sometimes lost.
//
// Frames: the transmitter frame has z up, x away from the person, y to their left. The hand
// frame (the back-of-hand sensor) has x distal (towards the fingertips), y radial (towards the
// thumb) and z dorsal (out of the back of the hand): a right hand.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "hal/glove.h"
#include "sim/glove/tracker_noise.h"
#include "sim/human_hand/grasp_style.h"

namespace apprentice::sim {

/// One long finger (index or little): abduction away from the middle finger, then flexion of
/// the metacarpophalangeal (MCP) and proximal interphalangeal (PIP) joints; the distal joint
/// follows the PIP at 2/3 (the usual DIP-PIP coupling).
struct FingerPosture {
  double abduction_rad = 0, mcp_flexion_rad = 0, pip_flexion_rad = 0;
};

/// The thumb: its carpometacarpal joint places it radially (in the palm plane, from the
/// distal axis towards the radial side) and palmarly (out of the palm plane, towards the
/// palm side); MCP and IP flexion curl it towards the fingers.
struct ThumbPosture {
  double radial_rad = 0, palmar_rad = 0;          ///< the carpometacarpal joint
  double mcp_flexion_rad = 0, ip_flexion_rad = 0;  ///< the curl
};

/// The hand's posture as the glove can see it.
struct HandPosture {
  ThumbPosture thumb;
  FingerPosture index;
  FingerPosture little;
};

/// Linear interpolation of every joint angle, s in [0, 1].
HandPosture interpolate(const HandPosture& a, const HandPosture& b, double s);
/// A posture from 10 joint angles in degrees: thumb radial, palmar, mcp, ip; index
/// abduction, mcp, pip; little abduction, mcp, pip.
HandPosture fromDegrees(const double degrees[10]);
/// The preshape of a grasp: its final posture with every flexion scaled by `opening`
/// (abductions and the thumb's placement kept).
HandPosture preshapeOf(const HandPosture& final_posture, double opening);

/// Hand dimensions (m) in the hand frame; scaled per user.
struct HandGeometry {
  Eigen::Vector3d index_base_m{0.050, 0.022, -0.018};   ///< index MCP
  Eigen::Vector3d little_base_m{0.040, -0.035, -0.018}; ///< little MCP
  Eigen::Vector3d thumb_base_m{-0.015, 0.030, -0.030};  ///< thumb CMC
  Eigen::Vector3d index_segments_m{0.045, 0.026, 0.020};
  Eigen::Vector3d little_segments_m{0.032, 0.019, 0.017};
  Eigen::Vector3d thumb_segments_m{0.046, 0.032, 0.028}; ///< metacarpal, proximal, distal
  double nail_sensor_offset_m = 0.008;  ///< fingertip sensors sit on the nail
  /// Every length times s.
  HandGeometry scaled(double s) const;
};

/// Fingertip sensor positions (m) in the hand frame for a posture: forward kinematics.
struct FingertipPositions {
  Eigen::Vector3d thumb_m, index_m, little_m;
};
FingertipPositions fingertips(const HandGeometry& geometry, const HandPosture& posture);

/// The ten grasp types of fig. 4.15, in the order of Cutkosky's taxonomy numbers.
const std::vector<std::string>& emulatedGraspNames();

/// Where a hand is on an object it holds with a grasp type (the emulator's own final grasp
/// pose, before any personal or per-trial wrist variation).
struct GraspPlacement {
  /// The hand frame's axes (columns: distal, radial, dorsal) in a frame with z up and x away
  /// from the person.
  Eigen::Matrix3d hand_axes;
  /// The object's centre in the hand frame (m).
  Eigen::Vector3d object_in_hand_m;
  /// Whether the hand opens into a preshape on the way (false for the platform: flat throughout).
  bool preshape_opens = true;
};
/// How grasp type grasp_index (emulatedGraspNames() order) takes an object of size_m with a
/// hand of scale hand_scale. Throws std::invalid_argument for an index out of range.
GraspPlacement graspPlacement(int grasp_index, double hand_scale, double size_m);

/// The person demonstrating: everything a seed fixes about them.
struct HumanUser {
  uint64_t seed = 0;
  double hand_scale = 1;              ///< hand size relative to the nominal hand (0.85-1.15)
  double finger_spread_rad = 0;       ///< added to every abduction
  double four_finger_spread_rad = 0;  ///< how wide this person takes the four-finger-thumb
  double mean_duration_s = 1;         ///< typical grasp duration (0.6-1.5 s)
  double preshape_opening = 0.4;      ///< preshape flexion as a fraction of the final one
  double prepare_end = 0.4;           ///< fraction of the grasp when the preshape is formed
  double approach_end = 0.85;         ///< fraction of the grasp when the hand arrives
  Eigen::Vector3d wrist_offset_rad{0, 0, 0};  ///< yaw, pitch, roll of the final wrist pose
  Eigen::Vector3d start_offset_m{0, 0, 0};    ///< where their hand rests before a grasp
  HandGeometry geometry;              ///< this person's scaled hand
  /// Per grasp type (emulatedGraspNames() order), 10 joint-angle offsets: thumb radial,
  /// palmar, mcp, ip; index abduction, mcp, pip; little abduction, mcp, pip (rad).
  std::vector<Eigen::Matrix<double, 10, 1>> style_rad;
  /// The way this person performs each grasp type (emulatedGraspNames() order); empty for an
  /// unstyled user, who performs every type the one way of the unstyled emulator.
  std::vector<GraspStyle> grasp_styles;
  /// Each sensor's own noise level (back of hand, thumb, index, little) times the tracker's
  /// per-sensor slow error and jitter; all 1 for an unstyled user.
  std::array<double, hal::kGloveSensors> sensor_noise_scale{1, 1, 1, 1};
  SampleTiming timing;                ///< how this person's glove samples arrive
  /// Draws a person from a seed.
  static HumanUser fromSeed(uint64_t seed);
  /// Draws the same person as fromSeed(seed), then their styles under config: one way per
  /// grasp type from styleCatalog(config), per-sensor noise levels and the sample timing.
  /// Throws std::invalid_argument for an invalid config.
  static HumanUser fromSeed(uint64_t seed, const StyleConfig& config);
  /// "user<seed>".
  std::string name() const;
};

/// One performed grasp: the glove samples and what was grasped.
struct GraspTrial {
  std::string grasp;
  std::string object;
  double object_size_m = 0;
  double duration_s = 0;
  /// 30 Hz, time from 0; a styled user's samples are taken with jitter around that grid and
  /// some are lost, and each time stamp says when its sample was taken.
  std::vector<hal::GloveReading> frames;
};

/// Performs grasps as one person.
class HumanGraspEmulator {
 public:
  HumanGraspEmulator(HumanUser user, GloveNoise noise);
  const HumanUser& user() const { return user_; }
  /// Performs `grasp` (a name from emulatedGraspNames()) once; all randomness of the trial
  /// (object, size, placement, timing, noise) comes from trial_seed. Throws std::invalid_argument
  /// for an unknown grasp name.
  GraspTrial perform(const std::string& grasp, uint64_t trial_seed) const;
  /// The noise-free final posture the user takes for `grasp` on an object of size_m.
  HandPosture finalPosture(int grasp_index, double size_m) const;

 private:
  HumanUser user_;
  GloveNoise noise_;
};

}  // namespace apprentice::sim
