#include "host/grasp/trajectory_recognizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "common/error.h"
#include "host/grasp/grasp_type.h"

namespace apprentice::grasp {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// log(exp(a) + exp(b)) without overflow.
double logAdd(double a, double b) {
  if (a == kNegInf) return b;
  if (b == kNegInf) return a;
  const double m = std::max(a, b);
  return m + std::log(std::exp(a - m) + std::exp(b - m));
}

// Eq. 4.9 normalization, resampling to k instants evenly spaced in time (by the frames' time
// stamps, `clock`), then the DFT components 1..f_c of each parameter.
TrajectoryFeatures featuresOf(const Eigen::MatrixXd& arm, const Eigen::VectorXd& clock,
                              const std::vector<double>& mn, const std::vector<double>& mx, int k,
                              int fc) {
  Eigen::MatrixXd norm = arm;
  for (int i = 0; i < kArmStateDim; ++i) {
    const double range = mx[i] - mn[i];
    norm.col(i) = (arm.col(i).array() - mn[i]) / (range > 1e-12 ? range : 1.0);  // eq. 4.9
  }
  const Eigen::MatrixXd r = resample(norm, clock, k);
  TrajectoryFeatures f;
  for (int i = 0; i < kArmStateDim; ++i) {
    const auto c = dftComponents(r.col(i), fc);
    f.insert(f.end(), c.begin(), c.end());
  }
  return f;
}

// Log votes per class for example u from every other example (eq. 4.10, in logs).
void logVotes(const Eigen::MatrixXd& d, int u, const std::vector<int>& labels, int classes,
              double sigma, bool leave_out, std::vector<double>& out) {
  out.assign(static_cast<size_t>(classes), kNegInf);
  const double norm = -std::log(sigma * std::sqrt(2 * M_PI));
  for (int v = 0; v < d.cols(); ++v) {
    if (leave_out && v == u) continue;
    double& c = out[static_cast<size_t>(labels[static_cast<size_t>(v)])];
    c = logAdd(c, norm - d(u, v) / (2 * sigma * sigma));
  }
}

// Leave-one-out rate plus a small tie-breaker: the mean vote share of the true class, so the
// search can tell apart weight sets with equal rates.
double looObjective(const Eigen::MatrixXd& d, const std::vector<int>& labels, int classes,
                    double sigma, double* rate_out) {
  const int n = static_cast<int>(d.rows());
  int correct = 0;
  double share = 0;
  std::vector<double> votes;
  for (int u = 0; u < n; ++u) {
    logVotes(d, u, labels, classes, sigma, true, votes);
    const int best = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    const int truth = labels[static_cast<size_t>(u)];
    if (best == truth) ++correct;
    double total = kNegInf;
    for (double v : votes) total = logAdd(total, v);
    if (total > kNegInf && votes[static_cast<size_t>(truth)] > kNegInf)
      share += std::exp(votes[static_cast<size_t>(truth)] - total);
  }
  const double rate = static_cast<double>(correct) / n;
  if (rate_out) *rate_out = rate;
  return rate + 1e-3 * share / n;
}

}  // namespace

double weightedTrajectoryDistance(const TrajectoryFeatures& x, const TrajectoryFeatures& y,
                                  const std::vector<double>& w, int fc) {
  if (x.size() != y.size() || x.size() != static_cast<size_t>(kArmStateDim * fc) ||
      w.size() != static_cast<size_t>(kArmStateDim))
    throw Error("trajectory features or weights have the wrong size");
  double d = 0;
  for (int i = 0; i < kArmStateDim; ++i) {
    double di = 0;
    for (int mu = 0; mu < fc; ++mu) di += std::norm(x[i * fc + mu] - y[i * fc + mu]);
    d += w[static_cast<size_t>(i)] * w[static_cast<size_t>(i)] * di;  // eq. 4.8
  }
  return d;
}

TrajectoryFeatures TrajectoryGraspRecognizer::features(const GloveRecording& rec) const {
  return featuresOf(armStateTrajectory(rec), sampleClock(rec), min_, max_, k_, fc_);
}

TrajectoryGraspRecognizer TrajectoryGraspRecognizer::train(
    const std::vector<GloveRecording>& training, const TrajectoryRecognizerOptions& opt) {
  if (opt.resample_k < 4 || opt.cutoff_fc < 1 || opt.cutoff_fc >= opt.resample_k / 2 + 1 ||
      !(opt.sigma > 0))
    throw Error("trajectory recognizer needs k >= 4, 1 <= f_c <= k/2 and sigma > 0");
  TrajectoryGraspRecognizer r;
  r.k_ = opt.resample_k;
  r.fc_ = opt.cutoff_fc;
  r.sigma_ = opt.sigma;
  r.grasps_ = trainingClasses(training);
  std::vector<Eigen::MatrixXd> arms;
  std::vector<Eigen::VectorXd> clocks;
  r.min_.assign(kArmStateDim, std::numeric_limits<double>::infinity());
  r.max_.assign(kArmStateDim, -std::numeric_limits<double>::infinity());
  for (const auto& rec : training) {
    arms.push_back(armStateTrajectory(rec));
    clocks.push_back(sampleClock(rec));
    for (int i = 0; i < kArmStateDim; ++i) {
      r.min_[i] = std::min(r.min_[i], arms.back().col(i).minCoeff());
      r.max_[i] = std::max(r.max_[i], arms.back().col(i).maxCoeff());
    }
    r.labels_.push_back(static_cast<int>(
        std::find(r.grasps_.begin(), r.grasps_.end(), rec.grasp()) - r.grasps_.begin()));
  }
  for (size_t e = 0; e < arms.size(); ++e)
    r.examples_.push_back(featuresOf(arms[e], clocks[e], r.min_, r.max_, r.k_, r.fc_));
  const int n = static_cast<int>(r.examples_.size());
  const int classes = static_cast<int>(r.grasps_.size());
  // Per-parameter squared DFT distances between every pair of examples.
  std::vector<Eigen::MatrixXd> dp(kArmStateDim, Eigen::MatrixXd::Zero(n, n));
  for (int u = 0; u < n; ++u)
    for (int v = u + 1; v < n; ++v)
      for (int i = 0; i < kArmStateDim; ++i) {
        double di = 0;
        for (int mu = 0; mu < r.fc_; ++mu)
          di += std::norm(r.examples_[u][i * r.fc_ + mu] - r.examples_[v][i * r.fc_ + mu]);
        dp[i](u, v) = dp[i](v, u) = di;
      }
  auto distances = [&](const std::vector<double>& w) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < kArmStateDim; ++i) d += w[i] * w[i] * dp[i];
    return d;
  };
  std::vector<double> best_w(kArmStateDim, 1.0);
  double best_obj = looObjective(distances(best_w), r.labels_, classes, r.sigma_, nullptr);
  if (opt.optimize_weights) {
    // 4.3.5.3: threshold accepting (Dueck and Scheuer 1990) over w_i in [0, 2].
    std::mt19937_64 rng(opt.seed);
    std::uniform_real_distribution<double> u01(0, 1);
    std::normal_distribution<double> step(0, 0.3);
    for (int restart = 0; restart < opt.restarts; ++restart) {
      std::vector<double> w(kArmStateDim, 1.0);
      if (restart > 0)
        for (auto& x : w) x = 0.5 + u01(rng);
      Eigen::MatrixXd d = distances(w);
      double obj = looObjective(d, r.labels_, classes, r.sigma_, nullptr);
      for (int it = 0; it < opt.iterations; ++it) {
        const double threshold = opt.threshold * (1.0 - static_cast<double>(it) / opt.iterations);
        const int i = static_cast<int>(rng() % kArmStateDim);
        const double wi = std::clamp(w[i] + step(rng), 0.0, 2.0);
        const Eigen::MatrixXd d_new = d + (wi * wi - w[i] * w[i]) * dp[i];
        const double obj_new = looObjective(d_new, r.labels_, classes, r.sigma_, nullptr);
        if (obj_new >= obj - threshold) {
          w[i] = wi;
          d = d_new;
          obj = obj_new;
          if (obj > best_obj) {
            best_obj = obj;
            best_w = w;
          }
        }
      }
    }
  }
  r.weights_ = best_w;
  looObjective(distances(best_w), r.labels_, classes, r.sigma_, &r.cv_rate_);
  return r;
}

std::vector<double> TrajectoryGraspRecognizer::scores(const GloveRecording& rec) const {
  const TrajectoryFeatures f = features(rec);
  Eigen::MatrixXd d(1, static_cast<Eigen::Index>(examples_.size()));
  for (size_t v = 0; v < examples_.size(); ++v)
    d(0, static_cast<Eigen::Index>(v)) = weightedTrajectoryDistance(f, examples_[v], weights_, fc_);
  std::vector<double> votes;
  logVotes(d, 0, labels_, static_cast<int>(grasps_.size()), sigma_, false, votes);
  return votes;
}

GraspRecognizerModel TrajectoryGraspRecognizer::toProto() const {
  GraspRecognizerModel m;
  TrajectoryRecognizerModel* t = m.mutable_trajectory();
  t->set_resample_k(static_cast<uint32_t>(k_));
  t->set_cutoff_fc(static_cast<uint32_t>(fc_));
  t->set_sigma(sigma_);
  for (int i = 0; i < kArmStateDim; ++i) {
    t->add_weights(weights_[i]);
    t->add_param_min(min_[i]);
    t->add_param_max(max_[i]);
  }
  for (const auto& g : grasps_) t->add_grasps(g);
  for (size_t e = 0; e < examples_.size(); ++e) {
    TrajectoryExample* x = t->add_examples();
    x->set_grasp(grasps_[static_cast<size_t>(labels_[e])]);
    for (const auto& c : examples_[e]) {
      x->add_features(c.real());
      x->add_features(c.imag());
    }
  }
  t->set_cv_rate(cv_rate_);
  m.set_fraction(1.0);
  return m;
}

TrajectoryGraspRecognizer TrajectoryGraspRecognizer::fromProto(const TrajectoryRecognizerModel& m,
                                                               const std::string& where) {
  TrajectoryGraspRecognizer r;
  r.k_ = static_cast<int>(m.resample_k());
  r.fc_ = static_cast<int>(m.cutoff_fc());
  r.sigma_ = m.sigma();
  if (r.k_ < 4 || r.fc_ < 1 || r.fc_ > r.k_ / 2 || !(r.sigma_ > 0) || !std::isfinite(r.sigma_))
    throw Error(where + ": trajectory model has k " + std::to_string(r.k_) + ", f_c " +
                std::to_string(r.fc_) + ", sigma " + std::to_string(r.sigma_));
  if (m.weights_size() != kArmStateDim || m.param_min_size() != kArmStateDim ||
      m.param_max_size() != kArmStateDim)
    throw Error(where + ": trajectory model needs 12 weights, param_min and param_max");
  for (int i = 0; i < kArmStateDim; ++i) {
    if (!std::isfinite(m.weights(i)) || !std::isfinite(m.param_min(i)) ||
        !std::isfinite(m.param_max(i)))
      throw Error(where + ": trajectory model parameter " + std::to_string(i) + " is not finite");
    r.weights_.push_back(m.weights(i));
    r.min_.push_back(m.param_min(i));
    r.max_.push_back(m.param_max(i));
  }
  for (const auto& g : m.grasps()) {
    graspTypeIndex(g, where);
    r.grasps_.push_back(g);
  }
  if (r.grasps_.size() < 2) throw Error(where + ": trajectory model knows fewer than 2 grasps");
  for (int e = 0; e < m.examples_size(); ++e) {
    const TrajectoryExample& x = m.examples(e);
    const auto it = std::find(r.grasps_.begin(), r.grasps_.end(), x.grasp());
    if (it == r.grasps_.end())
      throw Error(where + ": trajectory example " + std::to_string(e) + " has grasp '" +
                  x.grasp() + "' not in the model's list");
    if (x.features_size() != kArmStateDim * r.fc_ * 2)
      throw Error(where + ": trajectory example " + std::to_string(e) + " has " +
                  std::to_string(x.features_size()) + " values, expected " +
                  std::to_string(kArmStateDim * r.fc_ * 2));
    TrajectoryFeatures f;
    for (int c = 0; c < x.features_size(); c += 2) {
      if (!std::isfinite(x.features(c)) || !std::isfinite(x.features(c + 1)))
        throw Error(where + ": trajectory example " + std::to_string(e) + " is not finite");
      f.emplace_back(x.features(c), x.features(c + 1));
    }
    r.labels_.push_back(static_cast<int>(it - r.grasps_.begin()));
    r.examples_.push_back(std::move(f));
  }
  if (r.examples_.empty()) throw Error(where + ": trajectory model has no examples");
  r.cv_rate_ = m.cv_rate();
  return r;
}

}  // namespace apprentice::grasp
