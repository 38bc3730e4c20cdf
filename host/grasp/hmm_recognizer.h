// Recognizer 1 (thesis 4.3.4): each frame's nine fingertip coordinates (eq. 4.1) quantized to
// one of K = 50 posture clusters found by K-means on the training frames; one N = 5 state
// left-to-right discrete HMM per grasp type, trained by Baum-Welch; classification by the
// highest likelihood P(o_1 .. o_N | lambda_i) (eq. 4.3).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "host/grasp/recognizer.h"
#include "host/learning/codebook.h"
#include "host/learning/hmm.h"

namespace apprentice::grasp {

/// Training settings. K, N, the topology and Baum-Welch are the thesis's; the emission
/// smoothing and the codebook are chosen on the training set unless fixed here.
struct HmmRecognizerOptions {
  int clusters = 50;     ///< K posture symbols (4.3.4.1)
  int states = 5;        ///< N states per grasp HMM
  int max_jump = 1;      ///< left-to-right: state i may go to i .. i + max_jump
  int kmeans_attempts = 3;     ///< attempts inside one K-means run (lowest distortion kept)
  int codebook_restarts = 1;   ///< K-means runs from different seeds; the model selection
                               ///< keeps one (1 = the seed's codebook, no choice)
  uint64_t seed = 1;     ///< K-means seeding
  learning::BaumWelchOptions baum_welch{15, 1e-4, 1e-3};
  /// Emission smoothing: after Baum-Welch, B <- B S with S(k, l) proportional to
  /// exp(-|c_k - c_l|^2 / 2 h^2) over the codebook centres c, so a posture close to the
  /// trained ones keeps some of their probability. h in m; 0 = none; < 0 = chosen by
  /// cross-validation on the training set from smoothing_candidates_m.
  double emission_smoothing_m = -1;
  std::vector<double> smoothing_candidates_m = {0.0, 0.01, 0.015, 0.02, 0.025, 0.03};
  /// Cross-validation folds when the training set has a single user (>= 2).
  int trial_folds = 5;
};

/// How the setting chosen by cross-validation (codebook restart, smoothing width) was found.
/// Folds are the training users (leave one user out) when the training set has recordings of
/// two or more users, else each type's recordings dealt round-robin into trial_folds folds.
/// Only training recordings are used, with the codebooks trained on the whole training set.
/// The most held-out grasps right wins; among equals, the highest mean posterior of the true
/// type; exact ties keep the earlier candidate (smaller width, earlier restart).
struct HmmModelSelection {
  std::string folds;            ///< "users" or "trials"
  int fold_count = 0;
  double smoothing_m = 0;       ///< chosen
  double cv_rate = 0;           ///< held-out rate of the chosen setting
  double cv_posterior = 0;      ///< and its mean posterior of the true type
  int codebook = 0;             ///< chosen codebook restart
  struct Candidate {
    int codebook;
    double smoothing_m;
    double rate;
    double posterior;  ///< mean P(true type | O) over the held-out grasps, equal priors
  };
  std::vector<Candidate> candidates;  ///< every setting tried (empty when nothing was chosen)
};

/// Wall-clock seconds the training steps took (informative; never asserted on).
struct HmmTrainingTimes {
  double codebook_s = 0;  ///< K-means
  double hmms_s = 0;      ///< Baum-Welch of every grasp's HMM, including the model
                          ///< selection's cross-validation runs
};

class HmmGraspRecognizer final : public GraspRecognizer {
 public:
  /// Trains on labelled, validated recordings. Throws Error if a type has no recordings,
  /// there are fewer frames than clusters, or a smoothing width is negative or not finite.
  static HmmGraspRecognizer train(const std::vector<GloveRecording>& training,
                                  const HmmRecognizerOptions& options,
                                  HmmTrainingTimes* times = nullptr,
                                  HmmModelSelection* selection = nullptr);
  /// From a model file message; throws Error prefixed by where if inconsistent.
  static HmmGraspRecognizer fromProto(const HmmRecognizerModel& model, const std::string& where);

  std::string method() const override { return "hmm"; }
  const std::vector<std::string>& grasps() const override { return grasps_; }
  std::vector<double> scores(const GloveRecording& rec) const override;
  std::string scoreMeaning() const override { return "log-likelihood log P(O | lambda)"; }
  GraspRecognizerModel toProto() const override;

  /// The posture codebook.
  const learning::Codebook& codebook() const { return codebook_; }
  /// The HMM of grasps()[i].
  const learning::DiscreteHmm& hmm(int i) const { return hmms_.at(static_cast<size_t>(i)); }
  /// Posture symbols of a recording's frames.
  std::vector<int> symbols(const GloveRecording& rec) const;
  /// The emission smoothing width h (m) chosen at training; -1 for a model read from a file
  /// (the smoothing is in its emissions, the file does not record h).
  double emissionSmoothing() const { return smoothing_m_; }

 private:
  HmmGraspRecognizer(learning::Codebook codebook, std::vector<std::string> grasps,
                     std::vector<learning::DiscreteHmm> hmms, double smoothing_m);
  learning::Codebook codebook_;
  std::vector<std::string> grasps_;
  std::vector<learning::DiscreteHmm> hmms_;
  double smoothing_m_ = 0;
};

}  // namespace apprentice::grasp
