#include "host/grasp/hmm_recognizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "host/grasp/features.h"
#include "host/grasp/grasp_type.h"

namespace apprentice::grasp {

HmmGraspRecognizer::HmmGraspRecognizer(learning::Codebook codebook,
                                       std::vector<std::string> grasps,
                                       std::vector<learning::DiscreteHmm> hmms, double smoothing_m)
    : codebook_(std::move(codebook)),
      grasps_(std::move(grasps)),
      hmms_(std::move(hmms)),
      smoothing_m_(smoothing_m) {}

namespace {

// S(k, l) proportional to exp(-|c_k - c_l|^2 / 2 h^2), rows summing to 1.
Eigen::MatrixXd smoothingKernel(const learning::Codebook& codebook, double h) {
  const Eigen::MatrixXd& c = codebook.centres();
  const Eigen::Index k = c.rows();
  Eigen::MatrixXd s(k, k);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b)
      s(a, b) = std::exp(-(c.row(a) - c.row(b)).squaredNorm() / (2 * h * h));
  for (Eigen::Index a = 0; a < k; ++a) s.row(a) /= s.row(a).sum();
  return s;
}

learning::DiscreteHmm smoothed(const learning::DiscreteHmm& hmm, const Eigen::MatrixXd* kernel,
                               double floor) {
  if (!kernel) return hmm;
  Eigen::MatrixXd b = hmm.emission() * *kernel;
  learning::applyFloor(b, floor);
  return learning::DiscreteHmm(hmm.initialProbabilities(), hmm.transition(), b);
}

// One Baum-Welch-trained HMM per class, on the sequences whose class is given.
std::vector<learning::DiscreteHmm> trainHmms(const std::vector<std::vector<int>>& seqs,
                                             const std::vector<int>& cls, int classes,
                                             const std::vector<bool>& use,
                                             const HmmRecognizerOptions& opt,
                                             std::vector<bool>* trained) {
  std::vector<learning::DiscreteHmm> hmms;
  trained->assign(static_cast<size_t>(classes), false);
  for (int c = 0; c < classes; ++c) {
    std::vector<std::vector<int>> mine;
    for (size_t i = 0; i < seqs.size(); ++i)
      if (use[i] && cls[i] == c) mine.push_back(seqs[i]);
    if (mine.empty()) {  // a fold without this class: a placeholder it never wins with
      hmms.push_back(learning::DiscreteHmm::initial(opt.states, opt.clusters,
                                                    learning::HmmTopology::kLeftToRight,
                                                    opt.max_jump, 1));
      continue;
    }
    learning::DiscreteHmm hmm = learning::DiscreteHmm::leftToRightFromSegments(
        opt.states, opt.clusters, opt.max_jump, mine, opt.baum_welch.emission_floor);
    hmm.train(mine, opt.baum_welch);
    hmms.push_back(std::move(hmm));
    (*trained)[static_cast<size_t>(c)] = true;
  }
  return hmms;
}

}  // namespace

std::vector<int> HmmGraspRecognizer::symbols(const GloveRecording& rec) const {
  return codebook_.quantizeRows(evenFingertipFeatureSequence(rec));
}

HmmGraspRecognizer HmmGraspRecognizer::train(const std::vector<GloveRecording>& training,
                                             const HmmRecognizerOptions& opt,
                                             HmmTrainingTimes* times,
                                             HmmModelSelection* selection) {
  if (opt.states < 1 || opt.clusters < 2)
    throw Error("HMM recognizer needs states >= 1 and clusters >= 2");
  if (!std::isfinite(opt.emission_smoothing_m))
    throw Error("HMM emission smoothing width must be finite");
  for (double h : opt.smoothing_candidates_m)
    if (!(h >= 0) || !std::isfinite(h))
      throw Error("HMM emission smoothing candidates must be >= 0 m");
  if (opt.emission_smoothing_m < 0 && opt.smoothing_candidates_m.empty())
    throw Error("HMM emission smoothing is to be chosen but there are no candidates");
  const std::vector<std::string> classes = trainingClasses(training);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  // 4.3.4.1: K-means over every training frame's nine fingertip coordinates.
  std::vector<Eigen::MatrixXd> features;
  Eigen::Index rows = 0;
  for (const auto& r : training) {
    features.push_back(evenFingertipFeatureSequence(r));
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
  // Codebook restarts: K-means from different seeds; which one is kept is part of the model
  // selection below (K-means' own distortion says little about recognition).
  const int restarts = std::max(1, opt.codebook_restarts);
  std::vector<learning::Codebook> codebooks;
  for (int r = 0; r < restarts; ++r)
    codebooks.push_back(learning::Codebook::train(
        all, opt.clusters, opt.seed + 0x9E3779B9ull * static_cast<uint64_t>(r), opt.kmeans_attempts));
  const auto t1 = Clock::now();

  const int nc = static_cast<int>(classes.size());
  std::vector<int> cls;
  for (size_t i = 0; i < training.size(); ++i)
    cls.push_back(static_cast<int>(std::find(classes.begin(), classes.end(), training[i].grasp()) -
                                   classes.begin()));
  // Posture symbols of every training recording under a codebook.
  auto sequences = [&](const learning::Codebook& cb) {
    std::vector<std::vector<int>> out;
    for (const auto& f : features) out.push_back(cb.quantizeRows(f));
    return out;
  };
  const std::vector<double> widths = opt.emission_smoothing_m < 0
                                         ? opt.smoothing_candidates_m
                                         : std::vector<double>{opt.emission_smoothing_m};

  // Model selection on the training set only: leave one training user out, or
  // trials dealt round-robin into folds within each type.
  HmmModelSelection sel;
  int chosen_codebook = 0;
  double width = widths[0];
  if (static_cast<size_t>(restarts) * widths.size() > 1) {
    std::vector<std::string> users;
    for (const auto& r : training)
      if (std::find(users.begin(), users.end(), r.user()) == users.end()) users.push_back(r.user());
    std::vector<int> fold(training.size());
    if (users.size() >= 2) {
      sel.folds = "users";
      sel.fold_count = static_cast<int>(users.size());
      for (size_t i = 0; i < training.size(); ++i)
        fold[i] = static_cast<int>(std::find(users.begin(), users.end(), training[i].user()) -
                                   users.begin());
    } else {
      sel.folds = "trials";
      sel.fold_count = std::max(2, opt.trial_folds);
      std::vector<int> seen(static_cast<size_t>(nc), 0);
      for (size_t i = 0; i < training.size(); ++i)
        fold[i] = seen[static_cast<size_t>(cls[i])]++ % sel.fold_count;
    }
    int best_correct = -1;
    double best_posterior = -1;
    for (int r = 0; r < restarts; ++r) {
      const learning::Codebook& cb = codebooks[static_cast<size_t>(r)];
      std::vector<Eigen::MatrixXd> kernels;
      for (double h : widths) kernels.push_back(h > 0 ? smoothingKernel(cb, h) : Eigen::MatrixXd());
      {
        const auto seqs = sequences(cb);
        std::vector<int> correct(widths.size(), 0);
        std::vector<double> posterior(widths.size(), 0.0);
        for (int f = 0; f < sel.fold_count; ++f) {
          std::vector<bool> use(training.size());
          for (size_t i = 0; i < training.size(); ++i) use[i] = fold[i] != f;
          std::vector<bool> trained;
          const auto hmms = trainHmms(seqs, cls, nc, use, opt, &trained);
          for (size_t w = 0; w < widths.size(); ++w) {
            std::vector<learning::DiscreteHmm> sm;
            for (const auto& h : hmms)
              sm.push_back(smoothed(h, widths[w] > 0 ? &kernels[w] : nullptr,
                                    opt.baum_welch.emission_floor));
            for (size_t i = 0; i < training.size(); ++i) {
              if (use[i]) continue;
              int best = -1;
              std::vector<double> ll(static_cast<size_t>(nc),
                                     -std::numeric_limits<double>::infinity());
              for (int c = 0; c < nc; ++c) {
                if (!trained[static_cast<size_t>(c)]) continue;
                ll[static_cast<size_t>(c)] = sm[static_cast<size_t>(c)].logLikelihood(seqs[i]);
                if (best < 0 || ll[static_cast<size_t>(c)] > ll[static_cast<size_t>(best)]) best = c;
              }
              correct[w] += best == cls[i];
              // P(true type | O) with equal priors, the tie-breaker.
              double z = 0;
              for (double x : ll) z += std::exp(x - ll[static_cast<size_t>(best)]);
              const double p_true =
                  std::exp(ll[static_cast<size_t>(cls[i])] - ll[static_cast<size_t>(best)]) / z;
              posterior[w] += p_true;
            }
          }
        }
        for (size_t w = 0; w < widths.size(); ++w) {
          const double n = static_cast<double>(training.size());
          const double rate = correct[w] / n, post = posterior[w] / n;
          sel.candidates.push_back({r, widths[w], rate, post});
          // More held-out grasps right; among equals the higher mean posterior of the true
          // type; exact ties keep the earlier (simpler) setting.
          if (correct[w] > best_correct ||
              (correct[w] == best_correct && post > best_posterior + 1e-9)) {
            best_correct = correct[w];
            best_posterior = post;
            chosen_codebook = r;
            width = widths[w];
            sel.cv_rate = rate;
            sel.cv_posterior = post;
          }
        }
      }
    }
  }
  sel.codebook = chosen_codebook;
  sel.smoothing_m = width;

  // The final model: every training recording, the chosen settings.
  learning::Codebook codebook = codebooks[static_cast<size_t>(chosen_codebook)];
  std::vector<bool> trained;
  const std::vector<bool> use_all(training.size(), true);
  std::vector<learning::DiscreteHmm> hmms =
      trainHmms(sequences(codebook), cls, nc, use_all, opt, &trained);
  if (width > 0) {
    const Eigen::MatrixXd kernel = smoothingKernel(codebook, width);
    for (auto& h : hmms) h = smoothed(h, &kernel, opt.baum_welch.emission_floor);
  }
  const auto t2 = Clock::now();
  if (times) {
    times->codebook_s = std::chrono::duration<double>(t1 - t0).count();
    times->hmms_s = std::chrono::duration<double>(t2 - t1).count();
  }
  if (selection) *selection = sel;
  return HmmGraspRecognizer(std::move(codebook), classes, std::move(hmms), width);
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
  // The smoothing is already in the emissions; the file does not record its width.
  return HmmGraspRecognizer(std::move(codebook), std::move(grasps), std::move(hmms), -1.0);
}

}  // namespace apprentice::grasp
