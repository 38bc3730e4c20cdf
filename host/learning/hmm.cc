#include "host/learning/hmm.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "common/error.h"

namespace apprentice::learning {
namespace {

void checkRowStochastic(const Eigen::MatrixXd& m, const std::string& what) {
  for (int i = 0; i < m.rows(); ++i) {
    double sum = 0;
    for (int j = 0; j < m.cols(); ++j) {
      const double v = m(i, j);
      if (!std::isfinite(v) || v < 0)
        throw Error(what + " row " + std::to_string(i) + " column " + std::to_string(j) +
                    " is " + std::to_string(v) + ", not a probability");
      sum += v;
    }
    if (std::abs(sum - 1.0) > 1e-6)
      throw Error(what + " row " + std::to_string(i) + " sums to " + std::to_string(sum) +
                  ", not 1");
  }
}

void checkShapes(const Eigen::VectorXd& pi, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const auto n = pi.size();
  if (n == 0) throw Error("HMM has no states");
  if (a.rows() != n || a.cols() != n)
    throw Error("HMM transition matrix is " + std::to_string(a.rows()) + "x" +
                std::to_string(a.cols()) + ", expected " + std::to_string(n) + "x" +
                std::to_string(n));
  if (b.cols() != n)
    throw Error("HMM observation likelihoods have " + std::to_string(b.cols()) +
                " columns for " + std::to_string(n) + " states");
}

}  // namespace

void applyFloor(Eigen::MatrixXd& rows, double floor) {
  rows = rows.cwiseMax(floor);
  for (int i = 0; i < rows.rows(); ++i) rows.row(i) /= rows.row(i).sum();
}

void validateMarkovChain(const Eigen::VectorXd& initial, const Eigen::MatrixXd& transition) {
  if (initial.size() == 0) throw Error("HMM has no states");
  if (transition.rows() != initial.size() || transition.cols() != initial.size())
    throw Error("HMM transition matrix is " + std::to_string(transition.rows()) + "x" +
                std::to_string(transition.cols()) + " for " + std::to_string(initial.size()) +
                " states");
  checkRowStochastic(initial.transpose(), "HMM initial distribution");
  checkRowStochastic(transition, "HMM transition matrix");
}

double forwardLogLikelihood(const Eigen::VectorXd& initial, const Eigen::MatrixXd& transition,
                            const Eigen::MatrixXd& b) {
  checkShapes(initial, transition, b);
  const Eigen::Index t_len = b.rows();
  if (t_len == 0) return 0.0;
  // alpha_hat_1 = pi .* b(o_1) / c_1; alpha_hat_{t+1} = (A^T alpha_hat_t) .* b(o_{t+1}) / c_{t+1}
  Eigen::VectorXd alpha = initial.cwiseProduct(b.row(0).transpose());
  double log_p = 0;
  for (Eigen::Index t = 0;; ++t) {
    const double c = alpha.sum();
    if (!(c > 0)) return -std::numeric_limits<double>::infinity();
    log_p += std::log(c);
    alpha /= c;
    if (t + 1 == t_len) break;
    alpha = (transition.transpose() * alpha).cwiseProduct(b.row(t + 1).transpose());
  }
  return log_p;
}

ForwardBackward forwardBackward(const Eigen::VectorXd& initial,
                                const Eigen::MatrixXd& transition, const Eigen::MatrixXd& b) {
  checkShapes(initial, transition, b);
  const Eigen::Index t_len = b.rows(), n = initial.size();
  if (t_len == 0) throw Error("forward-backward on an empty observation sequence");
  ForwardBackward fb;
  fb.alpha_hat.resize(t_len, n);
  fb.beta_hat.resize(t_len, n);
  fb.scale.resize(t_len);
  Eigen::VectorXd alpha = initial.cwiseProduct(b.row(0).transpose());
  for (Eigen::Index t = 0; t < t_len; ++t) {
    if (t > 0) alpha = (transition.transpose() * alpha).cwiseProduct(b.row(t).transpose());
    const double c = alpha.sum();
    if (!(c > 0))
      throw Error("observation sequence is impossible under the model at step " +
                  std::to_string(t));
    fb.scale(t) = c;
    alpha /= c;
    fb.alpha_hat.row(t) = alpha.transpose();
  }
  fb.log_likelihood = fb.scale.array().log().sum();
  // beta_hat_T = 1; beta_hat_t = A (b(o_{t+1}) .* beta_hat_{t+1}) / c_{t+1}
  fb.beta_hat.row(t_len - 1).setOnes();
  fb.xi_sum = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index t = t_len - 2; t >= 0; --t) {
    const Eigen::VectorXd next =
        b.row(t + 1).transpose().cwiseProduct(fb.beta_hat.row(t + 1).transpose());
    fb.beta_hat.row(t) = (transition * next).transpose() / fb.scale(t + 1);
    // xi_t(i, j) = alpha_hat_t(i) a_ij b_j(o_{t+1}) beta_hat_{t+1}(j) / c_{t+1}
    fb.xi_sum += (fb.alpha_hat.row(t).transpose() * next.transpose()).cwiseProduct(transition) /
                 fb.scale(t + 1);
  }
  fb.gamma = fb.alpha_hat.cwiseProduct(fb.beta_hat);
  // Rounding only: each row already sums to 1 in exact arithmetic.
  for (Eigen::Index t = 0; t < t_len; ++t) fb.gamma.row(t) /= fb.gamma.row(t).sum();
  return fb;
}

MarkovChainReestimator::MarkovChainReestimator(int states)
    : gamma1_sum_(Eigen::VectorXd::Zero(states)), xi_sum_(Eigen::MatrixXd::Zero(states, states)) {
  if (states <= 0) throw Error("Markov chain needs at least one state");
}

void MarkovChainReestimator::add(const ForwardBackward& fb) {
  if (fb.gamma.cols() != gamma1_sum_.size())
    throw Error("forward-backward result has " + std::to_string(fb.gamma.cols()) +
                " states, the re-estimator " + std::to_string(gamma1_sum_.size()));
  gamma1_sum_ += fb.gamma.row(0).transpose();
  xi_sum_ += fb.xi_sum;
  ++sequences_;
}

Eigen::VectorXd MarkovChainReestimator::initial() const {
  if (sequences_ == 0) throw Error("Markov chain re-estimation without sequences");
  return gamma1_sum_ / sequences_;
}

Eigen::MatrixXd MarkovChainReestimator::transition(const Eigen::MatrixXd& fallback) const {
  Eigen::MatrixXd a = xi_sum_;
  for (int i = 0; i < a.rows(); ++i) {
    const double out = a.row(i).sum();
    if (out > 1e-300)
      a.row(i) /= out;
    else
      a.row(i) = fallback.row(i);
  }
  return a;
}

DiscreteHmm::DiscreteHmm(Eigen::VectorXd initial, Eigen::MatrixXd transition,
                         Eigen::MatrixXd emission)
    : initial_(std::move(initial)),
      transition_(std::move(transition)),
      emission_(std::move(emission)) {
  validateMarkovChain(initial_, transition_);
  if (emission_.rows() != initial_.size() || emission_.cols() == 0)
    throw Error("HMM emission matrix is " + std::to_string(emission_.rows()) + "x" +
                std::to_string(emission_.cols()) + " for " + std::to_string(initial_.size()) +
                " states");
  checkRowStochastic(emission_, "HMM emission matrix");
}

namespace {
Eigen::MatrixXd bakisTransitions(int n, int max_jump) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const int last = std::min(n - 1, i + max_jump);
    for (int j = i; j <= last; ++j) a(i, j) = 1.0 / (last - i + 1);
  }
  return a;
}
}  // namespace

DiscreteHmm DiscreteHmm::initial(int n, int m, HmmTopology topology, int max_jump,
                                 uint64_t seed) {
  if (n <= 0 || m <= 0)
    throw Error("HMM needs states > 0 and symbols > 0, got " + std::to_string(n) + " and " +
                std::to_string(m));
  if (topology == HmmTopology::kLeftToRight && max_jump < 1)
    throw Error("left-to-right HMM needs max_jump >= 1, got " + std::to_string(max_jump));
  Eigen::VectorXd pi;
  Eigen::MatrixXd a;
  if (topology == HmmTopology::kErgodic) {
    pi = Eigen::VectorXd::Constant(n, 1.0 / n);
    a = Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  } else {
    pi = Eigen::VectorXd::Zero(n);
    pi(0) = 1.0;
    a = bakisTransitions(n, max_jump);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(0.9, 1.1);
  Eigen::MatrixXd b(n, m);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < m; ++k) b(i, k) = jitter(rng);
  for (int i = 0; i < n; ++i) b.row(i) /= b.row(i).sum();
  return DiscreteHmm(pi, a, b);
}

DiscreteHmm DiscreteHmm::leftToRightFromSegments(int n, int m, int max_jump,
                                                 const std::vector<std::vector<int>>& seqs,
                                                 double floor) {
  if (n <= 0 || m <= 0) throw Error("HMM needs states > 0 and symbols > 0");
  if (max_jump < 1) throw Error("left-to-right HMM needs max_jump >= 1");
  if (seqs.empty()) throw Error("no training sequences for the HMM");
  Eigen::MatrixXd counts = Eigen::MatrixXd::Zero(n, m);
  double total_len = 0;
  for (size_t s = 0; s < seqs.size(); ++s) {
    const auto& o = seqs[s];
    if (o.empty()) throw Error("training sequence " + std::to_string(s) + " is empty");
    total_len += static_cast<double>(o.size());
    for (size_t t = 0; t < o.size(); ++t) {
      if (o[t] < 0 || o[t] >= m)
        throw Error("training sequence " + std::to_string(s) + " has symbol " +
                    std::to_string(o[t]) + " at step " + std::to_string(t) +
                    ", outside 0.." + std::to_string(m - 1));
      const int state = std::min(n - 1, static_cast<int>(t * n / o.size()));
      counts(state, o[t]) += 1;
    }
  }
  for (int i = 0; i < n; ++i)
    if (counts.row(i).sum() == 0) counts.row(i).setOnes();
  for (int i = 0; i < n; ++i) counts.row(i) /= counts.row(i).sum();
  applyFloor(counts, floor);
  // Mean dwell of L/N steps per state: a_ii = 1 - N/L, the rest to the allowed successors.
  const double dwell = std::max(1.0, total_len / seqs.size() / n);
  const double stay = 1.0 - 1.0 / dwell;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const int last = std::min(n - 1, i + max_jump);
    if (last == i) {
      a(i, i) = 1.0;
      continue;
    }
    a(i, i) = std::max(stay, 0.05);
    for (int j = i + 1; j <= last; ++j) a(i, j) = (1.0 - a(i, i)) / (last - i);
  }
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(n);
  pi(0) = 1.0;
  return DiscreteHmm(pi, a, counts);
}

Eigen::MatrixXd DiscreteHmm::emissionLikelihood(const std::vector<int>& o) const {
  Eigen::MatrixXd b(static_cast<Eigen::Index>(o.size()), states());
  for (size_t t = 0; t < o.size(); ++t) {
    if (o[t] < 0 || o[t] >= symbols())
      throw Error("observation " + std::to_string(t) + " is symbol " + std::to_string(o[t]) +
                  ", outside 0.." + std::to_string(symbols() - 1));
    b.row(static_cast<Eigen::Index>(t)) = emission_.col(o[t]).transpose();
  }
  return b;
}

double DiscreteHmm::logLikelihood(const std::vector<int>& o) const {
  return forwardLogLikelihood(initial_, transition_, emissionLikelihood(o));
}

BaumWelchReport DiscreteHmm::train(const std::vector<std::vector<int>>& seqs,
                                   const BaumWelchOptions& opt) {
  if (seqs.empty()) throw Error("Baum-Welch without training sequences");
  if (opt.max_iterations < 1) throw Error("Baum-Welch max_iterations must be >= 1");
  if (!(opt.emission_floor >= 0) || opt.emission_floor * symbols() >= 1.0)
    throw Error("emission floor " + std::to_string(opt.emission_floor) +
                " must be >= 0 and below 1/symbols");
  for (size_t s = 0; s < seqs.size(); ++s)
    if (seqs[s].empty()) throw Error("training sequence " + std::to_string(s) + " is empty");
  BaumWelchReport report;
  double previous = -std::numeric_limits<double>::infinity();
  for (int it = 0; it < opt.max_iterations; ++it) {
    MarkovChainReestimator chain(states());
    Eigen::MatrixXd symbol_counts = Eigen::MatrixXd::Zero(states(), symbols());
    double total = 0;
    for (size_t s = 0; s < seqs.size(); ++s) {
      ForwardBackward fb = forwardBackward(initial_, transition_, emissionLikelihood(seqs[s]));
      chain.add(fb);
      for (size_t t = 0; t < seqs[s].size(); ++t)
        symbol_counts.col(seqs[s][t]) += fb.gamma.row(static_cast<Eigen::Index>(t)).transpose();
      total += fb.log_likelihood;
    }
    const double mean = total / static_cast<double>(seqs.size());
    report.mean_log_likelihood.push_back(mean);
    report.iterations = it + 1;
    // M step (Rabiner 40a-40c over all sequences), then the floor.
    initial_ = chain.initial();
    transition_ = chain.transition(transition_);
    for (int i = 0; i < states(); ++i) {
      const double occupancy = symbol_counts.row(i).sum();
      if (occupancy > 1e-300) emission_.row(i) = symbol_counts.row(i) / occupancy;
    }
    applyFloor(emission_, opt.emission_floor);
    if (mean - previous < opt.tolerance) break;
    previous = mean;
  }
  return report;
}

}  // namespace apprentice::learning
