// The baseline of thesis 4.3.6.2: only the final posture counts. Training stores each
// example's mean fingertip positions over its last frames; a grasp is classified as its
// nearest neighbour among them by Euclidean fingertip distance.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "host/grasp/features.h"
#include "host/grasp/recognizer.h"

namespace apprentice::grasp {

class FinalPostureRecognizer final : public GraspRecognizer {
 public:
  /// Frames averaged at the end of a grasp (0.1 s at 30 Hz).
  static constexpr int kDefaultFinalFrames = 3;
  /// Stores the final postures of labelled, validated recordings.
  static FinalPostureRecognizer train(const std::vector<GloveRecording>& training,
                                      int final_frames = kDefaultFinalFrames);
  /// From a model file message; throws Error prefixed by where if inconsistent.
  static FinalPostureRecognizer fromProto(const FinalPostureModel& model, const std::string& where);

  std::string method() const override { return "baseline"; }
  const std::vector<std::string>& grasps() const override { return grasps_; }
  std::vector<double> scores(const GloveRecording& rec) const override;
  std::string scoreMeaning() const override {
    return "minus the nearest final-posture distance (m)";
  }
  GraspRecognizerModel toProto() const override;

  /// Mean fingertip features (m) over the last `final_frames` frames of a recording.
  static Eigen::Matrix<double, kPostureDim, 1> finalPosture(const GloveRecording& rec,
                                                            int final_frames);

 private:
  FinalPostureRecognizer() = default;
  int final_frames_ = kDefaultFinalFrames;
  std::vector<std::string> grasps_;
  std::vector<int> labels_;
  std::vector<Eigen::Matrix<double, kPostureDim, 1>> postures_;
};

}  // namespace apprentice::grasp
