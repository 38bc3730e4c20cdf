#include "host/grasp/intention_recognizer.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "host/grasp/recording.h"

namespace apprentice::grasp {

namespace {

constexpr uint64_t kSeedStep = 0x9E3779B97F4A7C15ull;

// P(type | O) with equal priors from log-likelihoods.
std::vector<double> posterior(std::vector<double> ll) {
  const double m = *std::max_element(ll.begin(), ll.end());
  if (!std::isfinite(m)) throw Error("intention: no finite HMM likelihood for a partial grasp");
  double z = 0;
  for (double& x : ll) z += (x = std::exp(x - m));
  for (double& x : ll) x /= z;
  return ll;
}

}  // namespace

HmmIntentionRecognizer HmmIntentionRecognizer::train(const std::vector<GloveRecording>& training,
                                                     const std::vector<double>& fractions,
                                                     const IntentionOptions& o) {
  if (o.codebooks < 1) throw Error("intention recognizer needs codebooks >= 1");
  if (!o.prefix_models && !o.full_grasp_models)
    throw Error("intention recognizer needs prefix models, full-grasp models or both");
  if (fractions.empty()) throw Error("intention recognizer: no fractions to train for");
  for (double f : fractions)
    if (!(f > 0 && f <= 1))
      throw Error("intention recognizer: fraction " + std::to_string(f) + " not in (0, 1]");
  HmmIntentionRecognizer r;
  r.grasps_ = trainingClasses(training);
  r.fractions_ = fractions;
  auto member_options = [&](int k) {
    HmmRecognizerOptions m = o.hmm;
    m.seed = o.hmm.seed + kSeedStep * static_cast<uint64_t>(k);
    return m;
  };
  if (o.full_grasp_models)
    for (int k = 0; k < o.codebooks; ++k)
      r.full_.push_back(HmmGraspRecognizer::train(training, member_options(k)));
  if (o.prefix_models) {
    for (double f : fractions) {
      std::vector<GloveRecording> cut;
      for (const auto& t : training) cut.push_back(firstFraction(t, f));
      std::vector<HmmGraspRecognizer> members;
      for (int k = 0; k < o.codebooks; ++k)
        members.push_back(HmmGraspRecognizer::train(cut, member_options(k)));
      r.prefix_.push_back(std::move(members));
    }
  }
  return r;
}

size_t HmmIntentionRecognizer::fractionIndex(double fraction) const {
  for (size_t i = 0; i < fractions_.size(); ++i)
    if (std::abs(fractions_[i] - fraction) < 1e-9) return i;
  throw Error("intention recognizer was not trained for fraction " + std::to_string(fraction));
}

std::vector<double> HmmIntentionRecognizer::posteriors(const GloveRecording& partial,
                                                       double fraction) const {
  std::vector<double> sum(grasps_.size(), 0.0);
  int n = 0;
  auto add = [&](const HmmGraspRecognizer& m) {
    const std::vector<double> p = posterior(m.scores(partial));
    for (size_t c = 0; c < sum.size(); ++c) sum[c] += p[c];
    ++n;
  };
  for (const auto& m : full_) add(m);
  if (!prefix_.empty())
    for (const auto& m : prefix_[fractionIndex(fraction)]) add(m);
  for (double& x : sum) x /= n;
  return sum;
}

int HmmIntentionRecognizer::classify(const GloveRecording& partial, double fraction) const {
  const std::vector<double> p = posteriors(partial, fraction);
  return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
}

const HmmGraspRecognizer& HmmIntentionRecognizer::singlePrefixModel(double fraction) const {
  if (prefix_.empty()) throw Error("intention recognizer has no prefix models");
  return prefix_[fractionIndex(fraction)].front();
}

int HmmIntentionRecognizer::members() const {
  return static_cast<int>(full_.size() + (prefix_.empty() ? 0 : prefix_.front().size()));
}

}  // namespace apprentice::grasp
