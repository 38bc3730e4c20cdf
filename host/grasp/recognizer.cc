#include "host/grasp/recognizer.h"

#include <algorithm>
#include <set>

#include "common/error.h"
#include "host/grasp/final_posture_recognizer.h"
#include "host/grasp/grasp_type.h"
#include "host/grasp/hmm_recognizer.h"
#include "host/grasp/trajectory_recognizer.h"

namespace apprentice::grasp {

int GraspRecognizer::classify(const GloveRecording& rec) const {
  const std::vector<double> s = scores(rec);
  return static_cast<int>(std::max_element(s.begin(), s.end()) - s.begin());
}

std::unique_ptr<GraspRecognizer> recognizerFromProto(const GraspRecognizerModel& m,
                                                     const std::string& where) {
  switch (m.method_case()) {
    case GraspRecognizerModel::kHmm:
      return std::make_unique<HmmGraspRecognizer>(HmmGraspRecognizer::fromProto(m.hmm(), where));
    case GraspRecognizerModel::kTrajectory:
      return std::make_unique<TrajectoryGraspRecognizer>(
          TrajectoryGraspRecognizer::fromProto(m.trajectory(), where));
    case GraspRecognizerModel::kBaseline:
      return std::make_unique<FinalPostureRecognizer>(
          FinalPostureRecognizer::fromProto(m.baseline(), where));
    case GraspRecognizerModel::METHOD_NOT_SET:
      break;
  }
  throw Error(where + ": not a grasp recognizer model (no hmm, trajectory or baseline)");
}

std::vector<std::string> trainingClasses(const std::vector<GloveRecording>& training) {
  std::set<int> present;
  for (size_t i = 0; i < training.size(); ++i) {
    if (training[i].grasp().empty())
      throw Error("training recording " + std::to_string(i) + " has no grasp label");
    present.insert(graspTypeIndex(training[i].grasp(), "training recording " + std::to_string(i)));
  }
  if (present.size() < 2)
    throw Error("training needs recordings of at least two grasp types, got " +
                std::to_string(present.size()));
  std::vector<std::string> out;
  for (int i : present) out.push_back(graspTypeNames()[static_cast<size_t>(i)]);
  return out;
}

}  // namespace apprentice::grasp
