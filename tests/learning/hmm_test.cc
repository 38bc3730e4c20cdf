#include "host/learning/hmm.h"

#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "common/error.h"

namespace apprentice::learning {
namespace {

// The classic two-state weather example (Wikipedia "Forward algorithm"/"Viterbi"):
// states rainy, sunny; observations walk, shop, clean.
DiscreteHmm weather() {
  Eigen::VectorXd pi(2);
  pi << 0.6, 0.4;
  Eigen::MatrixXd a(2, 2);
  a << 0.7, 0.3, 0.4, 0.6;
  Eigen::MatrixXd b(2, 3);
  b << 0.1, 0.4, 0.5, 0.6, 0.3, 0.1;
  return DiscreteHmm(pi, a, b);
}

// P(O | lambda) by summing over every state path: the definition the recursions must match.
double bruteForce(const DiscreteHmm& m, const std::vector<int>& o) {
  const int n = m.states();
  double total = 0;
  std::vector<int> path(o.size(), 0);
  std::function<void(size_t, double)> go = [&](size_t t, double p) {
    if (t == o.size()) {
      total += p;
      return;
    }
    for (int j = 0; j < n; ++j) {
      const double step = (t == 0 ? m.initialProbabilities()(j)
                                  : m.transition()(path[t - 1], j)) * m.emission()(j, o[t]);
      path[t] = j;
      go(t + 1, p * step);
    }
  };
  go(0, 1.0);
  return total;
}

TEST(HmmTest, WeatherExampleMatchesPublishedLikelihood) {
  const DiscreteHmm m = weather();
  // walk, shop, clean: 0.033612 (published value of the forward algorithm example).
  EXPECT_NEAR(std::exp(m.logLikelihood({0, 1, 2})), 0.033612, 1e-6);
  EXPECT_NEAR(bruteForce(m, {0, 1, 2}), 0.033612, 1e-6);
  // One observation: P(walk) = 0.6*0.1 + 0.4*0.6 = 0.30.
  EXPECT_NEAR(std::exp(m.logLikelihood({0})), 0.30, 1e-12);
  EXPECT_DOUBLE_EQ(m.logLikelihood({}), 0.0);
}

TEST(HmmTest, ScaledForwardMatchesBruteForceOnRandomModels) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 3, k = 4;
    Eigen::VectorXd pi(n);
    Eigen::MatrixXd a(n, n), b(n, k);
    for (int i = 0; i < n; ++i) pi(i) = u(rng);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) a(i, j) = u(rng);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < k; ++j) b(i, j) = u(rng);
    pi /= pi.sum();
    for (int i = 0; i < n; ++i) a.row(i) /= a.row(i).sum(), b.row(i) /= b.row(i).sum();
    const DiscreteHmm m(pi, a, b);
    std::vector<int> o;
    for (int t = 0; t < 6; ++t) o.push_back(static_cast<int>(rng() % k));
    EXPECT_NEAR(m.logLikelihood(o), std::log(bruteForce(m, o)), 1e-10);
  }
}

TEST(HmmTest, PosteriorsAreConsistent) {
  const DiscreteHmm m = weather();
  const std::vector<int> o = {0, 1, 2, 2, 0};
  const ForwardBackward fb = forwardBackward(m.initialProbabilities(), m.transition(),
                                             m.emissionLikelihood(o));
  EXPECT_NEAR(fb.log_likelihood, m.logLikelihood(o), 1e-12);
  for (int t = 0; t < 5; ++t) EXPECT_NEAR(fb.gamma.row(t).sum(), 1.0, 1e-12);
  // Expected transitions = T - 1; and summing xi over j gives gamma over t < T.
  EXPECT_NEAR(fb.xi_sum.sum(), 4.0, 1e-10);
  const Eigen::VectorXd departures = fb.gamma.topRows(4).colwise().sum().transpose();
  EXPECT_NEAR((fb.xi_sum.rowwise().sum() - departures).norm(), 0.0, 1e-10);
  // gamma_1(rainy) by brute force: P(q1 = rainy, O) / P(O).
  DiscreteHmm rainy_first(Eigen::Vector2d(1, 0), m.transition(), m.emission());
  const double p_rainy = 0.6 * std::exp(rainy_first.logLikelihood(o));
  EXPECT_NEAR(fb.gamma(0, 0), p_rainy / bruteForce(m, o), 1e-10);
}

TEST(HmmTest, LongSequenceDoesNotUnderflow) {
  const DiscreteHmm m = weather();
  std::vector<int> o(20000);
  for (size_t t = 0; t < o.size(); ++t) o[t] = static_cast<int>(t % 3);
  const double ll = m.logLikelihood(o);
  EXPECT_TRUE(std::isfinite(ll));
  EXPECT_LT(ll, -1000.0);  // the unscaled probability would be far below DBL_MIN
}

TEST(HmmTest, BaumWelchIncreasesLikelihoodAndRecoversStructure) {
  // Data from a known left-to-right model: three states emitting mostly 0, then 1, then 2.
  std::mt19937_64 rng(3);
  std::vector<std::vector<int>> seqs;
  for (int s = 0; s < 40; ++s) {
    std::vector<int> o;
    for (int state = 0; state < 3; ++state) {
      const int dwell = 3 + static_cast<int>(rng() % 4);
      for (int d = 0; d < dwell; ++d) o.push_back(rng() % 10 == 0 ? static_cast<int>(rng() % 3) : state);
    }
    seqs.push_back(o);
  }
  DiscreteHmm m = DiscreteHmm::initial(3, 3, HmmTopology::kLeftToRight, 1, 11);
  BaumWelchOptions opt;
  opt.max_iterations = 50;
  opt.tolerance = 1e-9;
  const BaumWelchReport r = m.train(seqs, opt);
  ASSERT_GE(r.iterations, 2);
  for (size_t i = 1; i < r.mean_log_likelihood.size(); ++i)
    EXPECT_GE(r.mean_log_likelihood[i], r.mean_log_likelihood[i - 1] - 1e-9) << i;
  // Structural zeros of the left-to-right topology survive re-estimation.
  EXPECT_EQ(m.transition()(1, 0), 0.0);
  EXPECT_EQ(m.transition()(0, 2), 0.0);
  EXPECT_EQ(m.transition()(2, 1), 0.0);
  EXPECT_DOUBLE_EQ(m.initialProbabilities()(0), 1.0);
  // Each state learned its symbol.
  for (int s = 0; s < 3; ++s) EXPECT_GT(m.emission()(s, s), 0.8) << s;
  // A sequence in the learned order is far likelier than the reverse.
  EXPECT_GT(m.logLikelihood({0, 0, 0, 1, 1, 1, 2, 2, 2}),
            m.logLikelihood({2, 2, 2, 1, 1, 1, 0, 0, 0}) + 10);
}

TEST(HmmTest, EmissionFloorKeepsUnseenSymbolsPossible) {
  std::vector<std::vector<int>> seqs(10, std::vector<int>{0, 0, 1, 1});
  DiscreteHmm m = DiscreteHmm::leftToRightFromSegments(2, 4, 1, seqs, 1e-3);
  BaumWelchOptions opt;
  opt.emission_floor = 1e-3;
  m.train(seqs, opt);
  EXPECT_GE(m.emission().minCoeff(), 0.9e-3);
  EXPECT_TRUE(std::isfinite(m.logLikelihood({3, 3, 2})));
  BaumWelchOptions no_floor;
  no_floor.emission_floor = 0;
  DiscreteHmm bare = DiscreteHmm::leftToRightFromSegments(2, 4, 1, seqs, 0);
  bare.train(seqs, no_floor);
  EXPECT_EQ(bare.logLikelihood({3, 3, 2}), -std::numeric_limits<double>::infinity());
}

TEST(HmmTest, RejectsMalformedModelsAndInput) {
  Eigen::MatrixXd a(2, 2);
  a << 0.5, 0.6, 0.4, 0.6;
  Eigen::MatrixXd b(2, 3);
  b << 0.1, 0.4, 0.5, 0.6, 0.3, 0.1;
  EXPECT_THROW(DiscreteHmm(Eigen::Vector2d(0.6, 0.4), a, b), Error);
  EXPECT_THROW(DiscreteHmm(Eigen::Vector3d(0.6, 0.4, 0), weather().transition(), b), Error);
  const DiscreteHmm m = weather();
  EXPECT_THROW(m.logLikelihood({0, 3}), Error);
  EXPECT_THROW(m.logLikelihood({-1}), Error);
  DiscreteHmm t = weather();
  EXPECT_THROW(t.train({}, BaumWelchOptions{}), Error);
  EXPECT_THROW(t.train({{0, 1}, {}}, BaumWelchOptions{}), Error);
  EXPECT_THROW(forwardBackward(m.initialProbabilities(), m.transition(), Eigen::MatrixXd(0, 2)),
               Error);
}

TEST(HmmTest, ContinuousObservationsUseTheSameRecursions) {
  // Per-step likelihoods from 1-D Gaussians: the generic entry point a continuous HMM uses.
  const Eigen::Vector2d mean(0.0, 5.0);
  const std::vector<double> x = {0.1, -0.2, 4.8, 5.1};
  Eigen::MatrixXd lik(4, 2);
  for (int t = 0; t < 4; ++t)
    for (int j = 0; j < 2; ++j)
      lik(t, j) = std::exp(-0.5 * std::pow(x[t] - mean(j), 2)) / std::sqrt(2 * M_PI);
  Eigen::Matrix2d a;
  a << 0.8, 0.2, 0.0, 1.0;
  const ForwardBackward fb = forwardBackward(Eigen::Vector2d(1, 0), a, lik);
  EXPECT_GT(fb.gamma(0, 0), 0.99);
  EXPECT_GT(fb.gamma(3, 1), 0.99);
  EXPECT_NEAR(fb.log_likelihood, forwardLogLikelihood(Eigen::Vector2d(1, 0), a, lik), 1e-12);
}

}  // namespace
}  // namespace apprentice::learning
