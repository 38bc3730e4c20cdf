#include "sim/human_hand/glove_recording.h"

#include <algorithm>
#include <stdexcept>

#include "sim/glove/glove_samples.h"

namespace apprentice::sim {

grasp::GloveRecording toRecording(const GraspTrial& trial, const std::string& user) {
  grasp::GloveRecording rec;
  rec.set_grasp(trial.grasp);
  rec.set_user(user);
  rec.set_rate_hz(hal::kGloveRateHz);
  rec.set_object(trial.object);
  rec.set_object_size_m(trial.object_size_m);
  for (const hal::GloveReading& r : trial.frames) *rec.add_frames() = toProto(r);
  return rec;
}

uint64_t trialSeed(int grasp_index, int n) {
  return 0x51ED270B27A5Full * static_cast<uint64_t>(grasp_index + 1) +
         0x2545F4914F6CDD1Dull * static_cast<uint64_t>(n + 1);
}

namespace {
std::vector<grasp::GloveRecording> performAll(const HumanGraspEmulator& person,
                                              const std::vector<std::string>& grasps, int first,
                                              int count) {
  if (first < 0 || count < 0) throw std::invalid_argument("negative trial range");
  const auto& names = emulatedGraspNames();
  std::vector<grasp::GloveRecording> out;
  for (const auto& g : grasps) {
    const auto it = std::find(names.begin(), names.end(), g);
    if (it == names.end()) throw std::invalid_argument("unknown grasp type '" + g + "'");
    const int gi = static_cast<int>(it - names.begin());
    for (int n = first; n < first + count; ++n)
      out.push_back(toRecording(person.perform(g, trialSeed(gi, n)), person.user().name()));
  }
  return out;
}
}  // namespace

std::vector<grasp::GloveRecording> synthesizeRecordings(uint64_t user_seed,
                                                        const std::vector<std::string>& grasps,
                                                        int first, int count,
                                                        const GloveNoise& noise) {
  return performAll(HumanGraspEmulator(HumanUser::fromSeed(user_seed), noise), grasps, first, count);
}

std::vector<grasp::GloveRecording> synthesizeStyledRecordings(uint64_t user_seed, const StyleConfig& styles,
                                                              const std::vector<std::string>& grasps,
                                                              int first, int count,
                                                              const GloveNoise& noise) {
  return performAll(HumanGraspEmulator(HumanUser::fromSeed(user_seed, styles), noise), grasps, first,
                    count);
}

}  // namespace apprentice::sim
