// The closed-loop simulated operator of thesis ch. 2: a person who watches the end
// effector (EE) and steers it along a path by moving the data glove's back-of-hand sensor.
// The firmware maps hand displacement to EE velocity (Teleop), so this person closes the loop
// through their eyes: they see the EE a reaction delay late, aim a little ahead along the
// path, steer back when they see a deviation, and their hand drifts and trembles.
//
// Model (docs/operator.md):
//   - perception: the EE position is sampled at every poseAt() call (the glove's 30 Hz) and
//     seen reaction_delay_s late (linear interpolation in the history), extrapolated by
//     prediction x reaction_delay_s at its seen velocity (a person's internal model);
//   - progress along the polyline is monotone: the current segment never goes back; the
//     "foot" is the seen EE's projection on the current segment, the "carrot" a point
//     lookahead_m further along the path than the furthest progress so far;
//   - desired hand velocity v = speed * unit(carrot - foot) + correction_gain * (foot - seen);
//     the speed is drawn per segment (speed_m_s, relative std speed_variation) and falls to
//     zero approaching the last waypoint (v <= end_gain * remaining arc length);
//   - unintended motion: a hand-velocity disturbance per axis, an Ornstein-Uhlenbeck process
//     of std drift_m_s and correlation time drift_time_s, the remnant (a noise proportional
//     to the wanted speed), plus white tremor of std tremor_m on the hand position;
//     everything random comes from the seed;
//   - the hand integrates desired velocity + disturbance (zero-order hold between samples),
//     palm down with a fixed orientation; the three fingertip sensors sit at fixed offsets;
//   - done when the current segment is the last and the seen EE is within 1.5 cm of the last
//     waypoint: the hand then holds still (tremor only); timed out after timeout_s.
#pragma once
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "proto/sim.pb.h"
#include "sim/glove/hand_motion.h"

namespace apprentice::sim {

/// The operator's parameters (see proto/sim.proto OperatorOptions); fromProto() takes the
/// fields that are set and leaves the rest at these defaults.
struct TeleoperatorOptions {
  double speed_m_s = 0.12;             ///< (0, 0.5]
  double speed_variation = 0.15;       ///< [0, 0.5]
  double reaction_delay_s = 0.2;       ///< [0, 1]
  double correction_gain_per_s = 1.0;  ///< (0, 10]
  double lookahead_m = 0.015;          ///< (0, 0.25]
  double drift_m_s = 0.03;             ///< [0, 0.2]
  double drift_time_s = 0.3;           ///< (0, 20]
  double tremor_m = 0.001;             ///< [0, 0.01]
  double glove_noise_m = 0.001;        ///< [0, 0.05]; applied by the caller (SimGlove::setNoise)
  double timeout_s = 0.0;              ///< 0: 3 x nominal duration + 10 s; else (0, 3600]
  /// How the operator slows down approaching the last waypoint (1/s): speed <= end_gain x
  /// remaining path length. Not in the proto; (0, 10].
  double end_gain_per_s = 1.5;
  /// How much of its own delay the person predicts away (an internal model): the seen EE is
  /// extrapolated by prediction x reaction_delay_s at its seen velocity (over the 0.1 s before
  /// the seen instant). [0, 1].
  double prediction = 0.5;
  /// Crossover-model adaptation (McRuer): a person keeps the loop's crossover frequency by
  /// raising their steering gain when the end effector answers sideways hand motion less
  /// than one to one. They estimate that sideways responsiveness from what they see (the EE,
  /// delayed) against what they feel their hand do, over this time constant (s); the
  /// correction gain is divided by the estimate, clamped to [adaptation_floor, 1].
  /// 0 switches the adaptation off. [0, 20].
  double adaptation_time_s = 1.5;
  double adaptation_floor = 0.25;  ///< (0, 1]
  /// The estimate leaves out this long after each turn onto a new segment (s): a turn's
  /// motion is not sideways motion. [0, 5].
  double adaptation_settle_s = 0.8;

  /// Levison's remnant: a noise on the hand velocity, per axis, of std remnant_ratio times
  /// the operator's wanted speed (an Ornstein-Uhlenbeck process of unit std and correlation
  /// time remnant_time_s, scaled at every sample). [0, 2] and (0, 5].
  double remnant_ratio = 0.0;
  double remnant_time_s = 0.1;

  /// Absent proto fields take the defaults above. Throws apprentice::Error (naming the field)
  /// when a value is not finite or out of range.
  static TeleoperatorOptions fromProto(const OperatorOptions& proto);
  /// Every field set (what the operator really ran with, for reports).
  OperatorOptions toProto() const;
  /// Throws apprentice::Error naming the first field out of range.
  void validate() const;
};

/// Checks a path: >= 2 points, finite, |coordinate| <= 10 m, no two consecutive points closer
/// than 1 mm, at most 1000 points. Throws apprentice::Error naming the point.
void validateOperatorPath(const std::vector<Eigen::Vector3d>& path_m);

/// Where the hand starts (back-of-hand sensor, transmitter frame): in front of the person.
Eigen::Vector3d defaultHandOrigin();

class Teleoperator final : public HandMotionSource {
 public:
  /// Returns the EE position now (robot base frame, m); called once per poseAt().
  using EePosition = std::function<Eigen::Vector3d()>;

  /// Throws apprentice::Error on a bad path or options (validateOperatorPath, validate()).
  Teleoperator(std::vector<Eigen::Vector3d> path_m, const TeleoperatorOptions& options,
               uint64_t seed, EePosition ee_position,
               const Eigen::Vector3d& hand_origin_m = defaultHandOrigin());

  /// True sensor poses at t_s since the operator started (called by SimGlove at 30 Hz, with
  /// increasing t_s). Always returns true: when done, the hand stays (with its tremor).
  bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) override;

  /// The hand rests where it is from now on (tremor only); not done, not active.
  void stop() { stopped_ = true; }

  bool started() const { return started_; }
  bool active() const { return !done_ && !stopped_; }
  bool done() const { return done_; }
  bool timedOut() const { return timed_out_; }
  bool stopped() const { return stopped_; }
  /// The segment the operator is steering along now (where the carrot lies).
  int segment() const { return carrot_segment_; }
  /// When (s since start) the operator turned onto each segment so far: entry j is the
  /// first time the carrot lay on segment j (entry 0 is 0).
  const std::vector<double>& segmentStartTimes_s() const { return segment_start_s_; }
  /// When done (s since start); 0 before.
  double endTime_s() const { return end_s_; }
  /// Progress along the path (m of arc length) and its total length.
  double progress_m() const { return progress_m_; }
  double pathLength_m() const { return cum_.back(); }
  double timeout_s() const { return timeout_s_; }
  /// The true hand (back-of-hand) position without tremor, and the last desired velocity.
  const Eigen::Vector3d& hand_m() const { return hand_; }
  const Eigen::Vector3d& desiredVelocity_m_s() const { return v_cmd_; }
  /// The EE position the operator saw at the last poseAt().
  const Eigen::Vector3d& seenEe_m() const { return seen_; }
  const std::vector<Eigen::Vector3d>& path_m() const { return path_; }
  const TeleoperatorOptions& options() const { return opt_; }
  /// The person's estimate of how much of their sideways hand motion the EE follows (1
  /// without a fixture; about (1 - k)/k with one), as used for the correction gain.
  double responsiveness() const { return responsiveness_; }

 private:
  Eigen::Vector3d seenAt(double t_s) const;
  Eigen::Vector3d pointAt(double s_m, int* segment) const;
  void steer(double t_s);

  std::vector<Eigen::Vector3d> path_;
  std::vector<double> cum_;  // arc length at each waypoint
  TeleoperatorOptions opt_;
  EePosition ee_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<double> segment_speed_;
  double timeout_s_ = 0.0;

  struct Sample {
    double t_s;
    Eigen::Vector3d p;     // the EE
    Eigen::Vector3d hand;  // the true hand (what the person feels), without tremor
  };
  Sample sampleAt(double t_s) const;
  void adapt(double t_s, double dt);
  double sxy_ = 0.0, sxx_ = 0.0;  // sideways EE-vs-hand velocity sums (adaptation)
  double responsiveness_ = 1.0;   // estimated sideways EE velocity per hand velocity
  std::vector<Sample> history_;  // trimmed to the last reaction delay + 1 s

  bool started_ = false, done_ = false, timed_out_ = false, stopped_ = false;
  double t_prev_ = 0.0, end_s_ = 0.0;
  int segment_ = 0;          // of the foot
  int carrot_segment_ = 0;
  double progress_m_ = 0.0;  // monotone arc length of the foot
  std::vector<double> segment_start_s_;
  Eigen::Vector3d hand_, v_cmd_ = Eigen::Vector3d::Zero(), drift_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d remnant_ = Eigen::Vector3d::Zero();  // unit-std OU process
  Eigen::Vector3d seen_ = Eigen::Vector3d::Zero();
};

}  // namespace apprentice::sim
