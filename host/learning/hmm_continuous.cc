#include "host/learning/hmm_continuous.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"
#include "host/learning/hmm.h"

namespace apprentice::learning {
namespace {

void floorRows(Eigen::MatrixXd& m, double floor) {
  if (floor <= 0) return;
  applyFloor(m, floor);
}

}  // namespace

MarkovChainTrainingReport reestimateMarkovChain(
    Eigen::VectorXd& initial, Eigen::MatrixXd& transition,
    const std::vector<Eigen::MatrixXd>& emission_likelihoods,
    const MarkovChainTrainingOptions& options) {
  validateMarkovChain(initial, transition);
  if (emission_likelihoods.empty()) throw Error("Markov chain re-estimation without sequences");
  if (options.max_iterations < 1) throw Error("Markov chain re-estimation needs max_iterations >= 1");
  if (!(options.probability_floor >= 0) || options.probability_floor * initial.size() >= 1)
    throw Error("Markov chain probability floor " + std::to_string(options.probability_floor) +
                " is not in [0, 1/N)");
  const int n = static_cast<int>(initial.size());
  for (size_t s = 0; s < emission_likelihoods.size(); ++s) {
    const Eigen::MatrixXd& b = emission_likelihoods[s];
    if (b.rows() == 0) throw Error("observation sequence " + std::to_string(s) + " is empty");
    if (b.cols() != n)
      throw Error("observation sequence " + std::to_string(s) + " has " +
                  std::to_string(b.cols()) + " likelihood columns for " + std::to_string(n) +
                  " states");
    if (!b.allFinite() || (b.array() < 0).any())
      throw Error("observation sequence " + std::to_string(s) +
                  " has a negative or non-finite likelihood");
  }
  MarkovChainTrainingReport report;
  double previous = -std::numeric_limits<double>::infinity();
  for (int it = 0; it < options.max_iterations; ++it) {
    MarkovChainReestimator acc(n);
    double sum_ll = 0;
    for (size_t s = 0; s < emission_likelihoods.size(); ++s) {
      ForwardBackward fb;
      try {
        fb = forwardBackward(initial, transition, emission_likelihoods[s]);
      } catch (const Error& e) {
        throw Error("observation sequence " + std::to_string(s) + ": " + e.what());
      }
      sum_ll += fb.log_likelihood;
      acc.add(fb);
    }
    const double mean_ll = sum_ll / static_cast<double>(emission_likelihoods.size());
    report.mean_log_likelihood.push_back(mean_ll);
    Eigen::MatrixXd new_pi = acc.initial().transpose();
    Eigen::MatrixXd new_a = acc.transition(transition);
    floorRows(new_pi, options.probability_floor);
    floorRows(new_a, options.probability_floor);
    const double change = std::max((new_pi.transpose() - initial).cwiseAbs().maxCoeff(),
                                   (new_a - transition).cwiseAbs().maxCoeff());
    initial = new_pi.transpose();
    transition = new_a;
    report.iterations = it + 1;
    if (mean_ll - previous < options.tolerance && change < options.parameter_tolerance) {
      report.converged = true;
      break;
    }
    previous = mean_ll;
  }
  return report;
}

}  // namespace apprentice::learning
