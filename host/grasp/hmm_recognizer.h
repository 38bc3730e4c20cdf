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

/// Training settings; defaults are the thesis's.
struct HmmRecognizerOptions {
  int clusters = 50;     ///< K posture symbols (4.3.4.1)
  int states = 5;        ///< N states per grasp HMM
  int max_jump = 1;      ///< left-to-right: state i may go to i .. i + max_jump
  int kmeans_attempts = 3;
  uint64_t seed = 1;     ///< K-means seeding
  learning::BaumWelchOptions baum_welch{15, 1e-4, 1e-3};
};

/// Wall-clock seconds the training steps took (informative; never asserted on).
struct HmmTrainingTimes {
  double codebook_s = 0;  ///< K-means
  double hmms_s = 0;      ///< Baum-Welch of every grasp's HMM
};

class HmmGraspRecognizer final : public GraspRecognizer {
 public:
  /// Trains on labelled, validated recordings. Throws Error if a type has no recordings or
  /// there are fewer frames than clusters.
  static HmmGraspRecognizer train(const std::vector<GloveRecording>& training,
                                  const HmmRecognizerOptions& options,
                                  HmmTrainingTimes* times = nullptr);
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

 private:
  HmmGraspRecognizer(learning::Codebook codebook, std::vector<std::string> grasps,
                     std::vector<learning::DiscreteHmm> hmms);
  learning::Codebook codebook_;
  std::vector<std::string> grasps_;
  std::vector<learning::DiscreteHmm> hmms_;
};

}  // namespace apprentice::grasp
