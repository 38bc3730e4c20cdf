#include "host/grasp/final_posture_recognizer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "host/grasp/grasp_type.h"

namespace apprentice::grasp {

Eigen::Matrix<double, kPostureDim, 1> FinalPostureRecognizer::finalPosture(
    const GloveRecording& rec, int final_frames) {
  if (rec.frames_size() == 0) throw Error("final posture of an empty recording");
  if (final_frames < 1) throw Error("final posture needs at least one frame");
  const int n = rec.frames_size(), from = std::max(0, n - final_frames);
  Eigen::Matrix<double, kPostureDim, 1> mean = Eigen::Matrix<double, kPostureDim, 1>::Zero();
  for (int t = from; t < n; ++t) mean += fingertipFeatures(rec.frames(t));
  return mean / (n - from);
}

FinalPostureRecognizer FinalPostureRecognizer::train(const std::vector<GloveRecording>& training,
                                                     int final_frames) {
  FinalPostureRecognizer r;
  r.final_frames_ = final_frames;
  r.grasps_ = trainingClasses(training);
  for (const auto& rec : training) {
    r.postures_.push_back(finalPosture(rec, final_frames));
    r.labels_.push_back(static_cast<int>(
        std::find(r.grasps_.begin(), r.grasps_.end(), rec.grasp()) - r.grasps_.begin()));
  }
  return r;
}

std::vector<double> FinalPostureRecognizer::scores(const GloveRecording& rec) const {
  const auto p = finalPosture(rec, final_frames_);
  std::vector<double> best(grasps_.size(), std::numeric_limits<double>::infinity());
  for (size_t e = 0; e < postures_.size(); ++e) {
    double& b = best[static_cast<size_t>(labels_[e])];
    b = std::min(b, (postures_[e] - p).norm());
  }
  for (auto& b : best) b = -b;
  return best;
}

GraspRecognizerModel FinalPostureRecognizer::toProto() const {
  GraspRecognizerModel m;
  FinalPostureModel* b = m.mutable_baseline();
  b->set_final_frames(static_cast<uint32_t>(final_frames_));
  for (const auto& g : grasps_) b->add_grasps(g);
  for (size_t e = 0; e < postures_.size(); ++e) {
    auto* x = b->add_examples();
    x->set_grasp(grasps_[static_cast<size_t>(labels_[e])]);
    for (int i = 0; i < kPostureDim; ++i) x->add_posture(postures_[e](i));
  }
  m.set_fraction(1.0);
  return m;
}

FinalPostureRecognizer FinalPostureRecognizer::fromProto(const FinalPostureModel& m,
                                                         const std::string& where) {
  FinalPostureRecognizer r;
  r.final_frames_ = static_cast<int>(m.final_frames());
  if (r.final_frames_ < 1) throw Error(where + ": baseline final_frames must be >= 1");
  for (const auto& g : m.grasps()) {
    graspTypeIndex(g, where);
    r.grasps_.push_back(g);
  }
  if (r.grasps_.size() < 2) throw Error(where + ": baseline knows fewer than 2 grasps");
  for (int e = 0; e < m.examples_size(); ++e) {
    const auto& x = m.examples(e);
    const auto it = std::find(r.grasps_.begin(), r.grasps_.end(), x.grasp());
    if (it == r.grasps_.end() || x.posture_size() != kPostureDim)
      throw Error(where + ": baseline example " + std::to_string(e) +
                  " has an unknown grasp or not 9 posture values");
    Eigen::Matrix<double, kPostureDim, 1> p;
    for (int i = 0; i < kPostureDim; ++i) p(i) = x.posture(i);
    if (!p.allFinite()) throw Error(where + ": baseline example " + std::to_string(e) + " is not finite");
    r.labels_.push_back(static_cast<int>(it - r.grasps_.begin()));
    r.postures_.push_back(p);
  }
  if (r.postures_.empty()) throw Error(where + ": baseline has no examples");
  return r;
}

}  // namespace apprentice::grasp
