#include "host/grasp/grasp_eval.h"

#include <cstdint>
#include <filesystem>

#include "common/error.h"
#include "host/common/report_values.h"
#include "host/grasp/grasp_type.h"
#include "host/grasp/plot.h"

namespace apprentice::grasp {
namespace {

google::protobuf::ListValue confusionRows(const Eigen::MatrixXi& m) {
  std::vector<std::vector<double>> rows(static_cast<size_t>(m.rows()));
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) rows[static_cast<size_t>(i)].push_back(m(i, j));
  return report::numberRows(rows);
}

Eigen::MatrixXi confusionMatrix(const google::protobuf::ListValue& rows) {
  const int n = rows.values_size();
  Eigen::MatrixXi m = Eigen::MatrixXi::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const auto& row = rows.values(i).list_value();
    for (int j = 0; j < row.values_size() && j < n; ++j) m(i, j) = static_cast<int>(row.values(j).number_value());
  }
  return m;
}

template <class T>
std::vector<T> vec(const google::protobuf::RepeatedField<T>& r) {
  return {r.begin(), r.end()};
}

void setRates(const std::vector<double>& from, google::protobuf::RepeatedField<double>* to) {
  to->Assign(from.begin(), from.end());
}

HmmSelectionReport selectionReport(const HmmModelSelection& s) {
  HmmSelectionReport r;
  r.set_emission_smoothing_m(s.smoothing_m);
  r.set_folds(s.folds.empty() ? "none" : s.folds);
  r.set_fold_count(static_cast<uint32_t>(s.fold_count));
  r.set_cv_rate(s.cv_rate);
  r.set_cv_posterior(s.cv_posterior);
  return r;
}

// The report's field of an evaluation method (evaluationMethods()).
const google::protobuf::FieldDescriptor* methodField(const std::string& method) {
  const auto* f = GraspEvalReport::descriptor()->FindFieldByName(method);
  if (!f || f->message_type() != GraspMethodReport::descriptor())
    throw Error("grasp eval: no report field for method '" + method + "'");
  return f;
}
GraspMethodReport* methodReport(GraspEvalReport& r, const std::string& method) {
  return static_cast<GraspMethodReport*>(r.GetReflection()->MutableMessage(&r, methodField(method)));
}
const GraspMethodReport& methodReport(const GraspEvalReport& r, const std::string& method) {
  return static_cast<const GraspMethodReport&>(r.GetReflection()->GetMessage(r, methodField(method)));
}

std::vector<GloveRecording> recordings(const RecordingSource& users, uint64_t user,
                                       const std::vector<std::string>& grasps, int first, int count) {
  std::vector<GloveRecording> r = users(user, grasps, first, count);
  if (r.size() != grasps.size() * static_cast<size_t>(count))
    throw Error("grasp eval: the recording source gave " + std::to_string(r.size()) + " recordings of user" +
                std::to_string(user) + ", not " + std::to_string(grasps.size() * static_cast<size_t>(count)));
  return r;
}

// The methods' options of a.intention_grasps's types (into *intention); throws naming the
// option at fault.
MethodOptions checkedOptions(const GraspEvalOptions& a, std::vector<std::string>* intention) {
  if (a.seed > UINT32_MAX - 3) throw Error("--seed must be at most " + std::to_string(UINT32_MAX - 3));
  if (a.single_per_grasp < 4 || a.single_per_grasp % 2)
    throw Error("--single-per-grasp must be even and >= 4 (half train, half test)");
  if (a.multi_train < 2 || a.multi_test < 1) throw Error("--multi-train >= 2 and --multi-test >= 1");
  if (a.restarts < 0 || a.iterations < 0) throw Error("--restarts and --iterations must be >= 0");
  *intention = parseGraspList(a.intention_grasps);
  MethodOptions opt = methodOptions(a.seed, a.hmm);
  if (!(a.emission_floor >= 0 && a.emission_floor * a.hmm.clusters < 1))
    throw Error("--emission-floor must be >= 0 and below 1/clusters");
  opt.hmm.baum_welch.emission_floor = a.emission_floor;
  if (a.baum_welch_iterations < 1) throw Error("--baum-welch-iterations must be >= 1");
  opt.hmm.baum_welch.max_iterations = a.baum_welch_iterations;
  if (a.intention_codebooks < 1) throw Error("--intention-codebooks must be >= 1");
  opt.intention_codebooks = a.intention_codebooks;
  opt.trajectory.restarts = a.restarts;
  opt.trajectory.iterations = a.iterations;
  opt.trajectory.optimize_weights = a.restarts > 0 && a.iterations > 0;
  return opt;
}

}  // namespace

GraspEvalReport evaluateGrasps(const GraspEvalOptions& a, const RecordingSource& users) {
  std::vector<std::string> intention;
  const MethodOptions opt = checkedOptions(a, &intention);
  if (!users) throw Error("grasp eval: no recording source");
  const auto& names = graspTypeNames();

  // Single user (4.3.6): one person, half the grasps train, half test.
  const uint64_t su = a.seed, m1 = a.seed + 1, m2 = a.seed + 2, m3 = a.seed + 3;
  const int half = a.single_per_grasp / 2;
  const auto single_train = recordings(users, su, names, 0, half);
  const auto single_test = recordings(users, su, names, half, half);
  // Multiple users: two people train, a third tests.
  auto multi_train = recordings(users, m1, names, 0, a.multi_train);
  const auto more = recordings(users, m2, names, 0, a.multi_train);
  multi_train.insert(multi_train.end(), more.begin(), more.end());
  const auto multi_test = recordings(users, m3, names, 0, a.multi_test);

  const SettingReport single = evaluateSetting(single_train, single_test, opt);
  const SettingReport multi = evaluateSetting(multi_train, multi_test, opt);
  std::vector<double> fractions;
  for (int i = 1; i <= 10; ++i) fractions.push_back(i / 10.0);
  const IntentionCurve int_single = evaluateIntention(single_train, single_test, intention, fractions, opt);
  const IntentionCurve int_multi = evaluateIntention(multi_train, multi_test, intention, fractions, opt);

  GraspEvalReport r;
  for (const auto& m : evaluationMethods()) {
    GraspMethodReport* mo = methodReport(r, m);
    const SettingResult& s = single.methods.at(m);
    const SettingResult& mu = multi.methods.at(m);
    mo->set_single_user(s.rate);
    mo->set_multi_user(mu.rate);
    setRates(s.rate_by_types, mo->mutable_single_user_by_types());
    setRates(mu.rate_by_types, mo->mutable_multi_user_by_types());
    *mo->mutable_single_user_confusion() = confusionRows(s.confusion);
    *mo->mutable_multi_user_confusion() = confusionRows(mu.confusion);
    setRates(int_single.rates.at(m), mo->mutable_intention_single_user());
    setRates(int_multi.rates.at(m), mo->mutable_intention_multi_user());
    if (m == "hmm") {
      setRates(int_single.rates.at("hmm_per_fraction"),
               mo->mutable_per_fraction()->mutable_intention_single_user_per_fraction());
      setRates(int_multi.rates.at("hmm_per_fraction"),
               mo->mutable_per_fraction()->mutable_intention_multi_user_per_fraction());
    }
  }
  *r.mutable_hmm_model_selection()->mutable_single_user() = selectionReport(single.hmm_selection);
  *r.mutable_hmm_model_selection()->mutable_multi_user() = selectionReport(multi.hmm_selection);
  for (const auto& n : names) r.add_grasps(n);
  for (const auto& n : intention) r.add_intention_grasps(n);
  setRates(fractions, r.mutable_fractions());
  for (size_t n = 2; n < names.size() + 1; ++n) r.add_types(static_cast<uint32_t>(n));
  GraspEvalUsers* u = r.mutable_users();
  u->set_seed(static_cast<uint32_t>(a.seed));
  u->set_single_user(static_cast<uint32_t>(su));
  u->add_multi_train(static_cast<uint32_t>(m1));
  u->add_multi_train(static_cast<uint32_t>(m2));
  u->set_multi_test(static_cast<uint32_t>(m3));
  // Training-time figure: the ten HMMs against scoring the same training set once.
  const double hmm_s = single.hmm_times.hmms_s, score_s = single.hmm_scoring_s;
  GraspTrainingTime* t = r.mutable_training_time();
  t->set_hmm_training_s(hmm_s);
  t->set_codebook_s(single.hmm_times.codebook_s);
  t->set_scoring_pass_s(score_s);
  t->set_training_over_scoring(score_s > 0 ? hmm_s / score_s : 0.0);
  t->set_training_recordings(static_cast<uint32_t>(single_train.size()));
  if (a.styled_users) *r.mutable_styled_users() = *a.styled_users;
  setRates(single.trajectory_weights, r.mutable_trajectory_weights_single_user());
  r.set_trajectory_cv_rate_single_user(single.trajectory_cv_rate);
  return r;
}

void writeGraspEvalPlots(const GraspEvalReport& r, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create directory: " + ec.message());
  const std::vector<std::string> names(r.grasps().begin(), r.grasps().end());
  const std::vector<double> types(r.types().begin(), r.types().end());
  const std::vector<double> fractions = vec(r.fractions());
  for (const bool single : {true, false}) {
    const std::string setting = single ? "single_user" : "multi_user";
    std::vector<PlotSeries> by_types, intention;
    for (const auto& m : evaluationMethods()) {
      const GraspMethodReport& mr = methodReport(r, m);
      by_types.push_back({m, vec(single ? mr.single_user_by_types() : mr.multi_user_by_types())});
      intention.push_back({m, vec(single ? mr.intention_single_user() : mr.intention_multi_user())});
    }
    writeLinePlot(dir + "/rate_vs_types_" + setting + ".png", "Recognition rate, " + setting + " (figs. 4.18/4.19)",
                  "number of grasp types", "rate", types, by_types, 0.0, 1.0);
    writeConfusionPlot(dir + "/confusion_hmm_" + setting + ".png", "HMM confusion, " + setting + " (fig. 4.20)",
                       names,
                       confusionMatrix(single ? r.hmm().single_user_confusion() : r.hmm().multi_user_confusion()));
    writeLinePlot(dir + "/intention_" + setting + ".png", "Intention, five grasp types, " + setting + " (fig. 4.21)",
                  "fraction of grasp completion", "rate", fractions, intention, 0.0, 1.0);
  }
}

}  // namespace apprentice::grasp
