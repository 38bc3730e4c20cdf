#include "host/grasp/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "host/grasp/final_posture_recognizer.h"
#include "host/grasp/grasp_type.h"
#include "host/grasp/intention_recognizer.h"
#include "host/grasp/recording.h"

namespace apprentice::grasp {

const std::vector<std::string>& evaluationMethods() {
  static const std::vector<std::string> m = {"hmm", "trajectory", "baseline"};
  return m;
}

MethodOptions methodOptions(uint64_t seed, const HmmSettings& hmm) {
  if (hmm.clusters < 2) throw Error("--clusters must be >= 2");
  if (hmm.states < 1) throw Error("--states must be >= 1");
  if (!std::isfinite(hmm.emission_smoothing_m))
    throw Error("--emission-smoothing-m must be a number (< 0: chosen by cross-validation)");
  MethodOptions o;
  o.hmm.seed = seed;
  o.hmm.clusters = hmm.clusters;
  o.hmm.states = hmm.states;
  o.hmm.emission_smoothing_m = hmm.emission_smoothing_m < 0 ? -1.0 : hmm.emission_smoothing_m;
  o.trajectory.seed = seed;
  return o;
}

std::unique_ptr<GraspRecognizer> trainRecognizer(const std::string& method,
                                                 const std::vector<GloveRecording>& training,
                                                 const MethodOptions& o) {
  if (method == "hmm")
    return std::make_unique<HmmGraspRecognizer>(HmmGraspRecognizer::train(training, o.hmm));
  if (method == "trajectory")
    return std::make_unique<TrajectoryGraspRecognizer>(
        TrajectoryGraspRecognizer::train(training, o.trajectory));
  if (method == "baseline")
    return std::make_unique<FinalPostureRecognizer>(
        FinalPostureRecognizer::train(training, o.baseline_final_frames));
  throw Error("unknown recognition method '" + method + "' (hmm, trajectory or baseline)");
}

ScoreTable scoreTests(const GraspRecognizer& r, const std::vector<GloveRecording>& tests) {
  ScoreTable t;
  const size_t types = graspTypeNames().size();
  std::vector<int> column;
  for (const auto& g : r.grasps()) column.push_back(graspTypeIndex(g));
  for (size_t s = 0; s < tests.size(); ++s) {
    if (tests[s].grasp().empty())
      throw Error("test recording " + std::to_string(s) + " has no grasp label");
    t.truth.push_back(graspTypeIndex(tests[s].grasp()));
    std::vector<double> row(types, -std::numeric_limits<double>::infinity());
    const std::vector<double> sc = r.scores(tests[s]);
    for (size_t i = 0; i < sc.size(); ++i) row[static_cast<size_t>(column[i])] = sc[i];
    t.scores.push_back(std::move(row));
  }
  return t;
}

SettingResult summarize(const ScoreTable& t) {
  const int types = static_cast<int>(graspTypeNames().size());
  SettingResult r;
  r.tests = static_cast<int>(t.truth.size());
  r.confusion = Eigen::MatrixXi::Zero(types, types);
  if (t.truth.empty()) throw Error("no test recordings to evaluate");
  auto best_in = [&](size_t s, unsigned mask) {
    int best = -1;
    for (int g = 0; g < types; ++g)
      if ((mask >> g) & 1u)
        if (best < 0 || t.scores[s][static_cast<size_t>(g)] > t.scores[s][static_cast<size_t>(best)])
          best = g;
    return best;
  };
  const unsigned all = (1u << types) - 1;
  int correct = 0;
  for (size_t s = 0; s < t.truth.size(); ++s) {
    const int p = best_in(s, all);
    ++r.confusion(t.truth[s], p);
    correct += p == t.truth[s];
  }
  r.rate = static_cast<double>(correct) / static_cast<double>(t.truth.size());
  // Figs. 4.18/4.19: mean over every subset of n types.
  std::vector<double> sum(static_cast<size_t>(types + 1), 0.0);
  std::vector<int> count(static_cast<size_t>(types + 1), 0);
  for (unsigned mask = 1; mask <= all; ++mask) {
    const int n = __builtin_popcount(mask);
    if (n < 2) continue;
    int in = 0, ok = 0;
    for (size_t s = 0; s < t.truth.size(); ++s) {
      if (!((mask >> t.truth[s]) & 1u)) continue;
      ++in;
      ok += best_in(s, mask) == t.truth[s];
    }
    if (in == 0) continue;
    sum[static_cast<size_t>(n)] += static_cast<double>(ok) / in;
    ++count[static_cast<size_t>(n)];
  }
  for (int n = 2; n <= types; ++n)
    r.rate_by_types.push_back(count[static_cast<size_t>(n)] ? sum[static_cast<size_t>(n)] /
                                                                  count[static_cast<size_t>(n)]
                                                            : 0.0);
  return r;
}

SettingReport evaluateSetting(const std::vector<GloveRecording>& training,
                              const std::vector<GloveRecording>& tests, const MethodOptions& o) {
  SettingReport rep;
  using Clock = std::chrono::steady_clock;
  {
    // Timings are the best of five runs: the machines are shared, and the least disturbed
    // run is the best estimate of the work itself. Training is deterministic, so every run
    // builds the same model.
    HmmGraspRecognizer hmm = HmmGraspRecognizer::train(training, o.hmm, &rep.hmm_times, &rep.hmm_selection);
    rep.hmm_scoring_s = std::numeric_limits<double>::infinity();
    for (int run = 0; run < 5; ++run) {
      if (run > 0) {
        HmmTrainingTimes t;
        hmm = HmmGraspRecognizer::train(training, o.hmm, &t);
        rep.hmm_times.codebook_s = std::min(rep.hmm_times.codebook_s, t.codebook_s);
        rep.hmm_times.hmms_s = std::min(rep.hmm_times.hmms_s, t.hmms_s);
      }
      const auto t0 = Clock::now();
      double sink = 0;
      for (const auto& r : training) sink += hmm.scores(r)[0];
      rep.hmm_scoring_s =
          std::min(rep.hmm_scoring_s, std::chrono::duration<double>(Clock::now() - t0).count());
      if (!std::isfinite(sink)) throw Error("HMM scoring of the training set gave no likelihood");
    }
    rep.methods["hmm"] = summarize(scoreTests(hmm, tests));
  }
  {
    TrajectoryGraspRecognizer tr = TrajectoryGraspRecognizer::train(training, o.trajectory);
    rep.trajectory_cv_rate = tr.crossValidationRate();
    rep.trajectory_weights = tr.weights();
    rep.methods["trajectory"] = summarize(scoreTests(tr, tests));
  }
  {
    FinalPostureRecognizer b = FinalPostureRecognizer::train(training, o.baseline_final_frames);
    rep.methods["baseline"] = summarize(scoreTests(b, tests));
  }
  return rep;
}

IntentionCurve evaluateIntention(const std::vector<GloveRecording>& training,
                                 const std::vector<GloveRecording>& tests,
                                 const std::vector<std::string>& grasps,
                                 const std::vector<double>& fractions, const MethodOptions& o) {
  auto keep = [&](const std::vector<GloveRecording>& in, double f) {
    std::vector<GloveRecording> out;
    for (const auto& r : in)
      if (std::find(grasps.begin(), grasps.end(), r.grasp()) != grasps.end())
        out.push_back(firstFraction(r, f));
    return out;
  };
  IntentionCurve c;
  c.fractions = fractions;
  const auto full_training = keep(training, 1.0);
  if (full_training.empty()) throw Error("intention evaluation: no training grasps of the chosen types");
  IntentionOptions io;
  io.hmm = o.hmm;
  io.codebooks = o.intention_codebooks;
  const HmmIntentionRecognizer intention = HmmIntentionRecognizer::train(full_training, fractions, io);
  for (double f : fractions) {
    const auto tr = keep(training, f), te = keep(tests, f);
    if (te.empty()) throw Error("intention evaluation: no test grasps of the chosen types");
    for (const auto& m : evaluationMethods()) {
      if (m == "hmm") {
        int ok = 0;
        for (const auto& t : te)
          ok += intention.grasps()[static_cast<size_t>(intention.classify(t, f))] == t.grasp();
        c.rates[m].push_back(static_cast<double>(ok) / static_cast<double>(te.size()));
        c.rates["hmm_per_fraction"].push_back(
            summarize(scoreTests(intention.singlePrefixModel(f), te)).rate);
        continue;
      }
      const auto rec = trainRecognizer(m, tr, o);
      c.rates[m].push_back(summarize(scoreTests(*rec, te)).rate);
    }
  }
  return c;
}

}  // namespace apprentice::grasp
