// Figures of one recorded teleoperation run (proto/fixture_run.proto): RMS
// perpendicular deviation from the intended and the followed path, duration, and for a
// detour (experiment 3, fig. 2.7) how fast the fixture let go and whether it took hold again.
// Also the conversions a recording needs: to a learning Demonstration, and host replays of
// the fixture's SVM and HMM estimates from the recorded hand motion.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "host/fixture/dead_zone_filter.h"
#include "host/fixture/scenario.h"
#include "proto/fixture.pb.h"
#include "proto/fixture_report.pb.h"
#include "proto/fixture_run.pb.h"

namespace apprentice::fixture_robot {

using fixture::Demonstration;
using fixture::FixtureModel;
using fixture::FixtureRun;
using fixture::RunPoint;
using fixture::DetourReport;
using fixture::RunFiguresReport;

/// Format version written in FixtureRun.format_version.
constexpr uint32_t kFixtureRunFormatVersion = 1;

/// Points of a recording as Eigen vectors, and back.
std::vector<Eigen::Vector3d> toPoints(const google::protobuf::RepeatedPtrField<RunPoint>& p);
Eigen::Vector3d toPoint(const RunPoint& p);
RunPoint toRunPoint(const Eigen::Vector3d& p);

/// The line states' directions of a model, in state order.
std::vector<Eigen::Vector3d> stateDirections(const FixtureModel& model);

/// Checks a recording read from a file: format version, >= 2 waypoints and followed points
/// (finite), samples finite with non-decreasing times, k in [0, 1], state >= -1, at least
/// two samples, finite duration >= 0, segment start times finite. Throws apprentice::Error
/// "<where>: ..." naming the field and sample.
void validateFixtureRun(const FixtureRun& run, const std::string& where);

/// Reads and validates a recording (errors name the path).
FixtureRun loadFixtureRun(const std::string& path);
/// Writes a recording atomically (binary .pb).
void saveFixtureRun(const std::string& path, const FixtureRun& run);

/// The end-effector positions with time of a recording: what the learning observes (2.4.1).
Demonstration runDemonstration(const FixtureRun& run);

/// A path segment of the followed path that is (or is not) on the intended path.
/// A followed segment lies on the intended path when its ends and midpoint are within
/// tolerance_m of it.
bool segmentOnPath(const std::vector<Eigen::Vector3d>& intended, const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b, double tolerance_m = 0.005);

/// What a run gives. Times in seconds; NaN where a figure does not apply.
struct RunFigures {
  int samples = 0;                 ///< telemetry samples from operator start to done
  double duration_s = 0;           ///< operator start to done (firmware time)
  double rms_deviation_m = 0;      ///< RMS perpendicular distance of the EE from the intended path
  double rms_from_followed_m = 0;  ///< the same from the followed path
  double max_deviation_m = 0;      ///< largest distance from the intended path
  double mean_k = 0;               ///< mean fixturing factor over the samples
  bool completed = false;          ///< operator reached the end, not timed out

  bool has_detour = false;          ///< the followed path leaves the intended one
  int leave_segment = -1;           ///< first followed segment that leaves the intended path
  int return_segment = -1;          ///< first later followed segment back on the intended path
  double leave_time_s = NAN;        ///< operator turned onto leave_segment
  double return_time_s = NAN;       ///< operator turned onto return_segment
  double k_drop_s = NAN;            ///< leave to the first k <= 0.6 (NaN: never)
  double release_s = NAN;           ///< leave to the first sample where the fixture no longer
                                    ///< holds the line left: k <= 0.6, or (with directions) a
                                    ///< most probable state not along that line (NaN: never)
  double detour_reach_m = NAN;      ///< farthest the EE got from the intended path between
                                    ///< leaving and returning
  bool detour_completed = false;    ///< completed, and detour_reach_m is at least the detour's
                                    ///< farthest corner's distance less kDetourReach_m
  bool regained = false;            ///< k >= 0.7 at some sample after return_time_s, with the
                                    ///< state of the return line (when directions are given)
  double regain_s = NAN;            ///< return to the first such sample

  /// Per intended segment (no detour), the share of its samples whose most probable state's
  /// direction is within 30 degrees of the segment direction; filled only with directions.
  std::vector<double> state_agreement;
  /// True when every intended segment's most common state points along it (within 30 deg).
  bool right_states = false;
};

/// How much of the detour's offset from the intended path the EE may fall short of (m).
constexpr double kDetourReach_m = 0.03;
/// k at or below this counts as the fixture letting go.
constexpr double kReleasedK = 0.6;
/// k at or above this counts as the fixture holding.
constexpr double kHoldingK = 0.7;

/// Figures of a validated recording. `directions` (the model's state directions, optional)
/// enables state_agreement and right_states, judged on the samples' states.
RunFigures computeRunFigures(const FixtureRun& run,
                             const std::vector<Eigen::Vector3d>* directions = nullptr);

/// The figures as the reports print them (proto/fixture_report.proto): NaN figures unset
/// (null). `fixture` is whether the fixture was applied; without it the fixture's own detour
/// figures (k drop, release, regain) are unset.
RunFiguresReport figuresReport(const RunFigures& figures, bool fixture);

/// Host replay of the fixture estimate over a recording, per telemetry sample: the SVM
/// probabilities P(i | x) of eq. 2.5 for the latest observation x, and the HMM state
/// probabilities, state and k of VirtualFixture (eq. 2.7, updated at every sample as the
/// firmware does by default, fixture.per_sample). Observations come from the glove's
/// back-of-hand samples, as in the firmware, or from the EE positions when the recording
/// has no hand samples.
struct FixtureReplay {
  std::vector<Eigen::VectorXd> svm;  ///< per sample, N (zeros before the first observation)
  std::vector<Eigen::VectorXd> hmm;  ///< per sample, N
  std::vector<int> state;            ///< per sample, -1 before the first observation
  std::vector<double> k;             ///< per sample
  bool from_hand = false;            ///< observations from the hand (else the EE)
};
FixtureReplay replayFixture(const FixtureRun& run, const FixtureModel& model);

}  // namespace apprentice::fixture_robot
