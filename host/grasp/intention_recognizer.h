// Intention recognition (thesis 4.3.6.4): the grasp type from the first part of a grasp.
// The HMM recognizer of 4.3.4 is the building block; the intention recognizer is its own
// model for partial grasps, an equal-weight mixture of the posteriors of
//  - HMM recognizers trained on the first fraction f of every training grasp (the thesis's
//    "trained and tested only on the first part of the grasp"), and
//  - HMM recognizers trained on the whole grasps, scoring the partial grasp by the forward
//    probability P(o_1 .. o_t | lambda), which does not require the final state,
// each from several K-means codebooks (different seeds). Every member chooses its emission
// smoothing by cross-validation on its own training set, as HmmGraspRecognizer does.
// Averaging over codebooks and over the two kinds of model removes most of the variance of
// one codebook and one smoothing choice on a small training set.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "host/grasp/hmm_recognizer.h"

namespace apprentice::grasp {

struct IntentionOptions {
  HmmRecognizerOptions hmm;      ///< every member's settings; member k uses seed hmm.seed + k * step
  int codebooks = 5;             ///< K-means codebooks (members per kind of model), >= 1
  bool prefix_models = true;     ///< members trained on the first fraction of each grasp
  bool full_grasp_models = true; ///< members trained on the whole grasps
};

class HmmIntentionRecognizer {
 public:
  /// Trains the full-grasp members once and the prefix members for every fraction in (0, 1].
  /// Throws Error on bad options or training data (see HmmGraspRecognizer::train).
  static HmmIntentionRecognizer train(const std::vector<GloveRecording>& training,
                                      const std::vector<double>& fractions,
                                      const IntentionOptions& options);

  /// Grasp types, in score order (taxonomy order of the training labels).
  const std::vector<std::string>& grasps() const { return grasps_; }
  const std::vector<double>& fractions() const { return fractions_; }
  /// Mean posterior P(type | partial grasp) over the members (equal priors per member), for a
  /// partial grasp that is the first `fraction` of a grasp; fraction must be one trained for
  /// (within 1e-9) when there are prefix members. Throws Error otherwise.
  std::vector<double> posteriors(const GloveRecording& partial, double fraction) const;
  /// Index into grasps() of the highest mean posterior (ties: the first).
  int classify(const GloveRecording& partial, double fraction) const;
  /// The prefix member of codebook 0 at `fraction`: the single per-fraction HMM recognizer
  /// (what `grasp train --fraction` builds), for comparison. Throws if there is none.
  const HmmGraspRecognizer& singlePrefixModel(double fraction) const;
  /// Number of members used for one partial grasp.
  int members() const;

 private:
  size_t fractionIndex(double fraction) const;
  std::vector<std::string> grasps_;
  std::vector<double> fractions_;
  std::vector<HmmGraspRecognizer> full_;                 ///< per codebook
  std::vector<std::vector<HmmGraspRecognizer>> prefix_;  ///< [fraction][codebook]
};

}  // namespace apprentice::grasp
