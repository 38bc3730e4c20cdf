// The experiments of thesis 4.3.6 on emulated users (`apprentice grasp eval`): one person
// trains and tests (single user), two train and a third tests (multiple users), for every
// method; rates against the number of grasp types, confusion matrices, the intention curve
// over grasp completion, the HMM training time against a baseline, and the figures of
// figs. 4.18-4.21. The recordings come from a RecordingSource the caller gives (the CLI
// passes the human hand emulator of sim/human_hand), so this library needs no simulator.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "host/grasp/evaluation.h"
#include "proto/grasp.pb.h"
#include "proto/grasp_report.pb.h"

namespace apprentice::grasp {

/// Recordings of one person: trials first .. first + count - 1 of every listed grasp type, grasp
/// by grasp, by the emulated user of user_seed (named "user<user_seed>"). Throws
/// apprentice::Error for a grasp it cannot perform.
using RecordingSource = std::function<std::vector<GloveRecording>(
    uint64_t user_seed, const std::vector<std::string>& grasps, int first, int count)>;

/// The settings of `grasp eval`; evaluateGrasps() checks them.
struct GraspEvalOptions {
  /// User seeds: seed is the single user; seed + 1 and seed + 2 train and seed + 3 tests in
  /// the multiple-user setting (at most 2^32 - 4, so every seed prints as a JSON number).
  uint64_t seed = 1;
  int single_per_grasp = 20;  ///< single-user grasps per type, half train and half test (even, >= 4)
  int multi_train = 10;       ///< grasps per type by each of the two training users (>= 2)
  int multi_test = 20;        ///< grasps per type by the test user (>= 1)
  /// The types of the intention curve, comma-separated (parseGraspList).
  std::string intention_grasps = "large_diameter,small_diameter,three_finger_thumb,precision_disc,platform";
  int intention_codebooks = 5;  ///< codebooks per kind of member of the HMM intention recognizer (>= 1)
  int restarts = 6;             ///< threshold-accepting weight sets of the trajectory method (0: all weights 1)
  int iterations = 250;         ///< threshold-accepting steps per weight set (>= 0)
  HmmSettings hmm;              ///< clusters, states, emission smoothing of the HMM recognizer
  double emission_floor = 1e-3; ///< Baum-Welch emission floor, in [0, 1 / clusters)
  int baum_welch_iterations = 15;  ///< most Baum-Welch iterations (>= 1)
  /// The style configuration the recording source's users were drawn under, when they are
  /// styled; copied into the report (the source itself says how the users perform).
  std::optional<GraspEvalStyledUsers> styled_users;
};

/// Runs the experiments on recordings from `users`. Throws apprentice::Error naming the
/// option (as the command line spells it) when an option is out of range.
GraspEvalReport evaluateGrasps(const GraspEvalOptions& options, const RecordingSource& users);

/// Writes the figures of a report into folder `dir` (created if missing): rate against the
/// number of grasp types (figs. 4.18, 4.19), the HMM confusion matrices (fig. 4.20) and the
/// intention curves (fig. 4.21), one PNG per setting. Throws apprentice::Error naming a file
/// that cannot be written.
void writeGraspEvalPlots(const GraspEvalReport& report, const std::string& dir);

}  // namespace apprentice::grasp
