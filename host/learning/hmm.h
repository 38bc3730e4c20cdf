// Hidden Markov models (thesis 2.2.1, used for grasps in 4.3.4): the scaled forward-backward
// recursions written once over per-time-step observation likelihoods, so the discrete model
// here and a continuous-observation model (Gaussian emissions, virtual fixtures) share them,
// and a discrete HMM trained with multi-sequence Baum-Welch.
//
// Scaling follows Rabiner (1989, sec. V.A): alpha_hat_t(i) = P(q_t = i | o_1..o_t),
// c_t = P(o_t | o_1..o_{t-1}), log P(O | lambda) = sum_t log c_t, so no sequence length
// underflows.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Dense>

namespace apprentice::learning {

/// Which transitions a model may have.
enum class HmmTopology {
  kErgodic,      ///< every state may follow every state
  kLeftToRight,  ///< Bakis: state i may go to i .. i + max_jump only; starts in state 0
};

/// The scaled forward-backward quantities of one observation sequence of length T through
/// an N-state model.
struct ForwardBackward {
  Eigen::MatrixXd alpha_hat;  ///< T x N, P(q_t = i | o_1..o_t)
  Eigen::MatrixXd beta_hat;   ///< T x N, backward variables scaled by the same c_t
  Eigen::VectorXd scale;      ///< T, c_t = P(o_t | o_1..o_{t-1})
  Eigen::MatrixXd gamma;      ///< T x N, P(q_t = i | O, lambda)
  Eigen::MatrixXd xi_sum;     ///< N x N, sum over t < T of P(q_t = i, q_{t+1} = j | O, lambda)
  double log_likelihood = 0;  ///< log P(O | lambda), natural log
};

/// Checks that pi (N) and A (N x N) are finite, non-negative, and stochastic (rows sum to 1
/// within 1e-6); throws apprentice::Error naming the offending row otherwise.
void validateMarkovChain(const Eigen::VectorXd& initial, const Eigen::MatrixXd& transition);

/// log P(O | lambda) by the scaled forward recursion. emission_likelihood is T x N with
/// entry (t, j) = b_j(o_t) (a probability for discrete symbols, a density for continuous
/// observations). Returns -infinity when the sequence is impossible under the model; an empty
/// sequence has log-likelihood 0. Throws Error if the column count is not N.
double forwardLogLikelihood(const Eigen::VectorXd& initial, const Eigen::MatrixXd& transition,
                            const Eigen::MatrixXd& emission_likelihood);

/// The full scaled forward-backward pass. Throws Error if T = 0, the shapes disagree, or the
/// sequence is impossible under the model (some c_t = 0).
ForwardBackward forwardBackward(const Eigen::VectorXd& initial,
                                const Eigen::MatrixXd& transition,
                                const Eigen::MatrixXd& emission_likelihood);

/// Accumulates the Baum-Welch statistics of pi and A over many sequences (Rabiner eqs. 40a,
/// 40b, 109) and re-estimates them; structural zeros of A stay zero. Emission statistics are
/// model-specific and kept by the model (discrete counts here, weighted means elsewhere).
class MarkovChainReestimator {
 public:
  /// Prepares sums for an N-state chain.
  explicit MarkovChainReestimator(int states);
  /// Adds one sequence's posterior statistics.
  void add(const ForwardBackward& fb);
  /// New pi: mean of gamma_1 over the sequences. Requires at least one add().
  Eigen::VectorXd initial() const;
  /// New A: expected transitions i->j over expected departures from i. A state never left
  /// in the data keeps the row `fallback` has.
  Eigen::MatrixXd transition(const Eigen::MatrixXd& fallback) const;
  /// Number of sequences added.
  int sequences() const { return sequences_; }

 private:
  Eigen::VectorXd gamma1_sum_;
  Eigen::MatrixXd xi_sum_;
  int sequences_ = 0;
};

/// Baum-Welch options.
struct BaumWelchOptions {
  int max_iterations = 30;          ///< upper bound on EM iterations
  double tolerance = 1e-4;          ///< stop when the mean per-sequence log-likelihood
                                    ///< improves by less than this (nats)
  double emission_floor = 1e-3;     ///< every b_j(k) is kept >= this after each M step, so an
                                    ///< unseen posture never makes a grasp impossible
};

/// What one training run did.
struct BaumWelchReport {
  int iterations = 0;                       ///< EM iterations performed
  std::vector<double> mean_log_likelihood;  ///< per iteration, before its M step (nats)
};

/// A discrete HMM lambda = (A, B, pi): N states, M symbols 0 .. M-1. The description; it has
/// no running state (recursions allocate their own).
class DiscreteHmm {
 public:
  /// Takes pi (N), A (N x N), B (N x M); throws Error unless all are stochastic.
  DiscreteHmm(Eigen::VectorXd initial, Eigen::MatrixXd transition, Eigen::MatrixXd emission);

  /// A starting model for Baum-Welch. Ergodic: uniform pi and A. Left-to-right: starts in
  /// state 0, a_ii = a_i,i+1..i+max_jump shared equally. B is uniform plus a seeded +-10%
  /// perturbation so ergodic states can separate.
  static DiscreteHmm initial(int states, int symbols, HmmTopology topology, int max_jump,
                             uint64_t seed);

  /// A left-to-right starting model whose state i emits what the i-th of N equal time
  /// segments of the training sequences contains (the usual segmental start for Bakis
  /// models); self-transitions match the mean segment length. Throws on empty input.
  static DiscreteHmm leftToRightFromSegments(int states, int symbols, int max_jump,
                                             const std::vector<std::vector<int>>& sequences,
                                             double emission_floor);

  int states() const { return static_cast<int>(initial_.size()); }
  int symbols() const { return static_cast<int>(emission_.cols()); }
  const Eigen::VectorXd& initialProbabilities() const { return initial_; }
  const Eigen::MatrixXd& transition() const { return transition_; }
  const Eigen::MatrixXd& emission() const { return emission_; }

  /// T x N matrix of b_j(o_t); throws Error naming the position of a symbol outside 0..M-1.
  Eigen::MatrixXd emissionLikelihood(const std::vector<int>& observations) const;
  /// log P(O | lambda) (natural log), eq. 4.3's score.
  double logLikelihood(const std::vector<int>& observations) const;
  /// Multi-sequence Baum-Welch (Rabiner eqs. 109-110) with the emission floor. Empty
  /// sequences are rejected with an Error naming their index.
  BaumWelchReport train(const std::vector<std::vector<int>>& sequences,
                        const BaumWelchOptions& options);

 private:
  Eigen::VectorXd initial_;
  Eigen::MatrixXd transition_;
  Eigen::MatrixXd emission_;
};

/// Row-stochastic floor: entries below floor raised to it, then each row renormalized.
void applyFloor(Eigen::MatrixXd& rows, double floor);

}  // namespace apprentice::learning
