// What the three grasp recognizers of thesis 4.3 have in common: one score per grasp type,
// the highest wins (eqs. 4.3, 4.11), and a protobuf model file.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "proto/grasp.pb.h"

namespace apprentice::grasp {

/// A trained grasp classifier (the description; it keeps no per-recording state).
class GraspRecognizer {
 public:
  virtual ~GraspRecognizer() = default;
  /// "hmm", "trajectory" or "baseline".
  virtual std::string method() const = 0;
  /// The grasp types it knows, in score order.
  virtual const std::vector<std::string>& grasps() const = 0;
  /// One score per grasp type, higher meaning likelier: log P(O | lambda_i) for the HMMs,
  /// the log of the kernel votes c_i for trajectories, minus the nearest final-posture
  /// distance (m) for the baseline. Throws Error on a recording it cannot use.
  virtual std::vector<double> scores(const GloveRecording& rec) const = 0;
  /// What scores() means, for printing.
  virtual std::string scoreMeaning() const = 0;
  /// The model file message.
  virtual GraspRecognizerModel toProto() const = 0;
  /// Index into grasps() of the highest score (ties: the first).
  int classify(const GloveRecording& rec) const;
};

/// Rebuilds a recognizer from a model file message; throws Error prefixed by `where` when the
/// model is inconsistent (sizes, unknown grasp names, non-stochastic HMMs ...).
std::unique_ptr<GraspRecognizer> recognizerFromProto(const GraspRecognizerModel& model,
                                                     const std::string& where);

/// Distinct grasp labels of a training set in taxonomy order; throws Error if any recording
/// is unlabelled or fewer than two types are present.
std::vector<std::string> trainingClasses(const std::vector<GloveRecording>& training);

}  // namespace apprentice::grasp
