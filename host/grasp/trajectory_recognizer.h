// Recognizer 2 (thesis 4.3.5): the 12-parameter ArmState trajectory relative to the final hand
// pose, each parameter normalized by the training workspace (eq. 4.9), resampled to k = 20
// points and reduced to its DFT components 1..f_c = 2 (eq. 4.5); the weighted distance of
// eq. 4.8; parameter weights by threshold accepting on the leave-one-out rate (4.3.5.3);
// classification by Gaussian kernel votes with sigma = 0.1 (eqs. 4.10, 4.11).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "host/grasp/features.h"
#include "host/grasp/recognizer.h"

namespace apprentice::grasp {

/// Training settings; defaults are the thesis's where it gives them.
struct TrajectoryRecognizerOptions {
  int resample_k = 20;          ///< points per trajectory
  int cutoff_fc = 2;            ///< DFT components used, eq. 4.6
  double sigma = 0.1;           ///< vote kernel width, eq. 4.10
  bool optimize_weights = true; ///< threshold accepting; false keeps all w_i = 1
  int restarts = 6;             ///< weight sets searched (the thesis tried 50)
  int iterations = 250;         ///< random steps per weight set
  double threshold = 0.02;      ///< initial acceptance threshold (fraction of the rate),
                                ///< lowered linearly to 0
  uint64_t seed = 1;
};

/// Per-parameter DFT features of one trajectory: kArmStateDim x f_c complex values.
using TrajectoryFeatures = std::vector<std::complex<double>>;

class TrajectoryGraspRecognizer final : public GraspRecognizer {
 public:
  /// Trains on labelled, validated recordings (at least two per type for leave-one-out).
  static TrajectoryGraspRecognizer train(const std::vector<GloveRecording>& training,
                                         const TrajectoryRecognizerOptions& options);
  /// From a model file message; throws Error prefixed by where if inconsistent.
  static TrajectoryGraspRecognizer fromProto(const TrajectoryRecognizerModel& model,
                                             const std::string& where);

  std::string method() const override { return "trajectory"; }
  const std::vector<std::string>& grasps() const override { return grasps_; }
  std::vector<double> scores(const GloveRecording& rec) const override;
  std::string scoreMeaning() const override { return "log of the kernel votes log c_i"; }
  GraspRecognizerModel toProto() const override;

  /// The weights w_i of eq. 4.8, one per ArmState parameter.
  const std::vector<double>& weights() const { return weights_; }
  /// Leave-one-out recognition rate on the training set with the final weights.
  double crossValidationRate() const { return cv_rate_; }
  /// DFT features of a recording under this model's normalization.
  TrajectoryFeatures features(const GloveRecording& rec) const;

 private:
  TrajectoryGraspRecognizer() = default;
  int k_ = 20, fc_ = 2;
  double sigma_ = 0.1;
  std::vector<double> weights_, min_, max_;
  std::vector<std::string> grasps_;
  std::vector<int> labels_;  // index into grasps_ per example
  std::vector<TrajectoryFeatures> examples_;
  double cv_rate_ = 0;
};

/// Eq. 4.8: sum_i w_i^2 sum_mu |X_i(mu) - Y_i(mu)|^2 over kArmStateDim parameters.
double weightedTrajectoryDistance(const TrajectoryFeatures& x, const TrajectoryFeatures& y,
                                  const std::vector<double>& weights, int cutoff_fc);

}  // namespace apprentice::grasp
