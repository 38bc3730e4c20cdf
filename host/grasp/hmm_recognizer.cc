#include "host/grasp/hmm_recognizer.h"

#include <chrono>

#include "host/common/error.h"
#include "host/grasp/features.h"
#include "host/grasp/grasp_type.h"

namespace apprentice::grasp {

HmmGraspRecognizer::HmmGraspRecognizer(learning::Codebook codebook,
                                       std::vector<std::string> grasps,
                                       std::vector<learning::DiscreteHmm> hmms)
    : codebook_(std::move(codebook)), grasps_(std::move(grasps)), hmms_(std::move(hmms)) {}

std::vector<int> HmmGraspRecognizer::symbols(const GloveRecording& rec) const {
  return codebook_.quantizeRows(fingertipFeatureSequence(rec));
}

HmmGraspRecognizer HmmGraspRecognizer::train(const std::vector<GloveRecording>& training,
                                             const HmmRecognizerOptions& opt,
                                             HmmTrainingTimes* times) {
  if (opt.states < 1 || opt.clusters < 2)
    throw Error("HMM recognizer needs states >= 1 and clusters >= 2");
  const std::vector<std::string> classes = trainingClasses(training);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  // 4.3.4.1: K-means over every training frame's nine fingertip coordinates.
  std::vector<Eigen::MatrixXd> features;
  Eigen::Index rows = 0;
  for (const auto& r : training) {
    features.push_back(fingertipFeatureSequence(r));
    rows += features.back().rows();
  }
  Eigen::MatrixXd all(rows, kPostureDim);
  Eigen::Index at = 0;
  for (const auto& f : features) {
    all.middleRows(at, f.rows()) = f;
    at += f.rows();
  }
  if (rows < opt.clusters)
    throw Error("HMM training: " + std::to_string(rows) + " frames for " +
                std::to_string(opt.clusters) + " posture clusters");
  learning::Codebook codebook =
      learning::Codebook::train(all, opt.clusters, opt.seed, opt.kmeans_attempts);
  const auto t1 = Clock::now();
  // One left-to-right HMM per grasp type.
  std::vector<learning::DiscreteHmm> hmms;
  for (const auto& name : classes) {
    std::vector<std::vector<int>> seqs;
    for (size_t i = 0; i < training.size(); ++i)
      if (training[i].grasp() == name) seqs.push_back(codebook.quantizeRows(features[i]));
    learning::DiscreteHmm hmm = learning::DiscreteHmm::leftToRightFromSegments(
        opt.states, opt.clusters, opt.max_jump, seqs, opt.baum_welch.emission_floor);
    hmm.train(seqs, opt.baum_welch);
    hmms.push_back(std::move(hmm));
  }
  const auto t2 = Clock::now();
  if (times) {
    times->codebook_s = std::chrono::duration<double>(t1 - t0).count();
    times->hmms_s = std::chrono::duration<double>(t2 - t1).count();
  }
  return HmmGraspRecognizer(std::move(codebook), classes, std::move(hmms));
}

std::vector<double> HmmGraspRecognizer::scores(const GloveRecording& rec) const {
  const std::vector<int> o = symbols(rec);
  std::vector<double> s;
  for (const auto& h : hmms_) s.push_back(h.logLikelihood(o));  // eq. 4.3
  return s;
}

GraspRecognizerModel HmmGraspRecognizer::toProto() const {
  GraspRecognizerModel m;
  HmmRecognizerModel* h = m.mutable_hmm();
  h->set_feature_dim(static_cast<uint32_t>(codebook_.dimension()));
  h->set_clusters(static_cast<uint32_t>(codebook_.clusters()));
  for (int r = 0; r < codebook_.clusters(); ++r)
    for (int c = 0; c < codebook_.dimension(); ++c) h->add_codebook(codebook_.centres()(r, c));
  for (size_t i = 0; i < grasps_.size(); ++i) {
    h->add_grasps(grasps_[i]);
    const auto& hmm = hmms_[i];
    DiscreteHmm* d = h->add_hmms();
    d->set_states(static_cast<uint32_t>(hmm.states()));
    d->set_symbols(static_cast<uint32_t>(hmm.symbols()));
    for (int a = 0; a < hmm.states(); ++a) d->add_initial(hmm.initialProbabilities()(a));
    for (int a = 0; a < hmm.states(); ++a)
      for (int b = 0; b < hmm.states(); ++b) d->add_transition(hmm.transition()(a, b));
    for (int a = 0; a < hmm.states(); ++a)
      for (int b = 0; b < hmm.symbols(); ++b) d->add_emission(hmm.emission()(a, b));
  }
  m.set_fraction(1.0);
  return m;
}

HmmGraspRecognizer HmmGraspRecognizer::fromProto(const HmmRecognizerModel& m,
                                                 const std::string& where) {
  const int k = static_cast<int>(m.clusters()), d = static_cast<int>(m.feature_dim());
  if (d != kPostureDim)
    throw Error(where + ": hmm.feature_dim is " + std::to_string(d) + ", expected 9");
  if (k < 1 || m.codebook_size() != k * d)
    throw Error(where + ": hmm.codebook has " + std::to_string(m.codebook_size()) +
                " values for " + std::to_string(k) + " clusters of dimension 9");
  Eigen::MatrixXd centres(k, d);
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < d; ++c) centres(r, c) = m.codebook(r * d + c);
  learning::Codebook codebook(centres);
  if (m.grasps_size() != m.hmms_size() || m.grasps_size() < 2)
    throw Error(where + ": hmm has " + std::to_string(m.grasps_size()) + " grasp names and " +
                std::to_string(m.hmms_size()) + " models; need equal numbers, at least 2");
  std::vector<std::string> grasps;
  std::vector<learning::DiscreteHmm> hmms;
  for (int i = 0; i < m.hmms_size(); ++i) {
    const std::string at = where + ": hmm.hmms[" + std::to_string(i) + "]";
    graspTypeIndex(m.grasps(i), where);
    grasps.push_back(m.grasps(i));
    const DiscreteHmm& p = m.hmms(i);
    const int n = static_cast<int>(p.states());
    if (n < 1 || static_cast<int>(p.symbols()) != k || p.initial_size() != n ||
        p.transition_size() != n * n || p.emission_size() != n * k)
      throw Error(at + " has inconsistent sizes (states " + std::to_string(n) + ", symbols " +
                  std::to_string(p.symbols()) + ", codebook " + std::to_string(k) + ")");
    Eigen::VectorXd pi(n);
    Eigen::MatrixXd a(n, n), b(n, k);
    for (int x = 0; x < n; ++x) pi(x) = p.initial(x);
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < n; ++y) a(x, y) = p.transition(x * n + y);
    for (int x = 0; x < n; ++x)
      for (int y = 0; y < k; ++y) b(x, y) = p.emission(x * k + y);
    try {
      hmms.emplace_back(pi, a, b);
    } catch (const Error& e) {
      throw Error(at + ": " + e.what());
    }
  }
  return HmmGraspRecognizer(std::move(codebook), std::move(grasps), std::move(hmms));
}

}  // namespace apprentice::grasp
