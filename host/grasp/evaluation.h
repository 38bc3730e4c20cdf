// The experiments of thesis 4.3.6 on recorded or emulated grasps: recognition rate of each
// method (HMM, trajectory, final-posture baseline), rate against the number of grasp types
// averaged over all subsets (figs. 4.18, 4.19), confusion matrix (fig. 4.20) and the
// intention curve over grasp completion (fig. 4.21).
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "host/grasp/hmm_recognizer.h"
#include "host/grasp/recognizer.h"
#include "host/grasp/trajectory_recognizer.h"

namespace apprentice::grasp {

/// The three methods, in report order.
const std::vector<std::string>& evaluationMethods();

/// Settings of every method.
struct MethodOptions {
  HmmRecognizerOptions hmm;
  TrajectoryRecognizerOptions trajectory;
  int baseline_final_frames = 3;
  /// Codebooks per kind of member of the HMM intention recognizer (intention_recognizer.h).
  int intention_codebooks = 5;
};

/// The HMM recognizer's settings a command sets (`grasp train` and `grasp eval`).
struct HmmSettings {
  int clusters = 50;                 ///< posture clusters K (>= 2)
  int states = 5;                    ///< states per grasp HMM (>= 1)
  double emission_smoothing_m = -1;  ///< emission smoothing width h (m); < 0: chosen by cross-validation
};

/// MethodOptions with the HMM settings, `seed` seeding K-means and the trajectory weight
/// search. Throws apprentice::Error naming the option (as the command line spells it).
MethodOptions methodOptions(uint64_t seed, const HmmSettings& hmm);

/// Trains `method` ("hmm", "trajectory" or "baseline") on labelled recordings.
std::unique_ptr<GraspRecognizer> trainRecognizer(const std::string& method,
                                                 const std::vector<GloveRecording>& training,
                                                 const MethodOptions& options);

/// Test scores laid out by taxonomy index: scores[s][g] for test sample s and grasp type g of
/// graspTypeNames() (-infinity for a type the recognizer does not know); truth[s] likewise.
struct ScoreTable {
  std::vector<std::vector<double>> scores;
  std::vector<int> truth;
};
ScoreTable scoreTests(const GraspRecognizer& recognizer, const std::vector<GloveRecording>& tests);

/// What one method achieved on one train/test split.
struct SettingResult {
  double rate = 0;                  ///< fraction of test grasps classified right, all types
  std::vector<double> rate_by_types;///< [n - 2] = mean rate over all n-type subsets, n = 2..10
  Eigen::MatrixXi confusion;        ///< 10 x 10, row = true type, column = recognized type
  int tests = 0;                    ///< test grasps
};

/// Rate, subset curve and confusion from a score table. A subset's rate counts only its own
/// types' test grasps, classified by the best score among its types; subsets with no test
/// grasps are skipped.
SettingResult summarize(const ScoreTable& table);

/// A whole split for every method, plus how long training the HMMs took.
struct SettingReport {
  std::map<std::string, SettingResult> methods;
  HmmTrainingTimes hmm_times;       ///< K-means and Baum-Welch of all HMMs (s), best of 5
  double hmm_scoring_s = 0;         ///< the baseline for the training time: scoring every
                                    ///< training recording with every HMM once (s), best of 5
  HmmModelSelection hmm_selection;  ///< merging and smoothing chosen on the training set
  double trajectory_cv_rate = 0;    ///< leave-one-out rate with the learned weights
  std::vector<double> trajectory_weights;  ///< the learned w_i of eq. 4.8
};
SettingReport evaluateSetting(const std::vector<GloveRecording>& training,
                              const std::vector<GloveRecording>& tests,
                              const MethodOptions& options);

/// Rates against grasp completion on the first fraction of every grasp of the given types
/// (4.3.6.4). "trajectory" and "baseline" are trained and tested on that first fraction.
/// "hmm" is the HMM intention recognizer (HmmIntentionRecognizer: prefix and full-grasp HMMs
/// over several codebooks); "hmm_per_fraction" is its single prefix member of codebook 0,
/// one HMM recognizer trained on the first fraction (the thesis's setting, kept to compare).
struct IntentionCurve {
  std::vector<double> fractions;
  std::map<std::string, std::vector<double>> rates;  ///< per method, per fraction
};
IntentionCurve evaluateIntention(const std::vector<GloveRecording>& training,
                                 const std::vector<GloveRecording>& tests,
                                 const std::vector<std::string>& grasps,
                                 const std::vector<double>& fractions,
                                 const MethodOptions& options);

}  // namespace apprentice::grasp
