// Baum-Welch for an HMM whose observation likelihoods are given, not learned (thesis 2.4.3,
// 2.4.4): with an SVM probability estimator the observation probabilities B(t, j) =
// P(x_t | state j) of eq. 2.6 are fixed by the classifier, so only A and pi are re-estimated.
// Built on the scaled forward-backward recursions of hmm.h.
#pragma once
#include <vector>

#include <Eigen/Dense>

namespace apprentice::learning {

/// Options of re-estimating A and pi from fixed per-step likelihoods.
struct MarkovChainTrainingOptions {
  int max_iterations = 100;   ///< upper bound on EM iterations
  double tolerance = 1e-6;    ///< "until stable": stop when the mean per-sequence
                              ///< log-likelihood improves by less than this (nats) and no
                              ///< entry of A or pi moved by more than `parameter_tolerance`
  double parameter_tolerance = 1e-4;  ///< largest change of an entry of A or pi (probability)
  double probability_floor = 0;  ///< after each M step every entry of A and pi is raised to at
                                 ///< least this and rows renormalized (0: no floor)
};

/// What one re-estimation did.
struct MarkovChainTrainingReport {
  int iterations = 0;                       ///< EM iterations performed
  bool converged = false;                   ///< stopped by the tolerances, not the cap
  std::vector<double> mean_log_likelihood;  ///< per iteration, before its M step (nats)
};

/// Re-estimates pi (N) and A (N x N) in place by multi-sequence Baum-Welch (Rabiner 1989
/// eqs. 40a, 40b, 109) given each sequence's T_s x N likelihoods B(t, j); B itself is not
/// changed (eq. 2.6: it comes from a probability estimator). Rows of A for states never
/// left in the data keep their previous values. Throws apprentice::Error when there are no
/// sequences, a sequence is empty, shapes disagree, pi/A are not stochastic, or a sequence is
/// impossible under the model.
MarkovChainTrainingReport reestimateMarkovChain(
    Eigen::VectorXd& initial, Eigen::MatrixXd& transition,
    const std::vector<Eigen::MatrixXd>& emission_likelihoods,
    const MarkovChainTrainingOptions& options = {});

}  // namespace apprentice::learning
