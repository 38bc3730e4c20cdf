#include "host/learning/codebook.h"

#include <random>

#include <gtest/gtest.h>

#include "common/error.h"

namespace apprentice::learning {
namespace {

TEST(CodebookTest, FindsWellSeparatedClustersAndQuantizes) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.01);
  const Eigen::Vector3d c0(0, 0, 0), c1(1, 0, 0), c2(0, 1, 1);
  Eigen::MatrixXd data(300, 3);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d c = i % 3 == 0 ? c0 : i % 3 == 1 ? c1 : c2;
    data.row(i) = (c + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).transpose();
  }
  const Codebook cb = Codebook::train(data, 3, 42);
  ASSERT_EQ(cb.clusters(), 3);
  ASSERT_EQ(cb.dimension(), 3);
  // Every true centre has a learned centre within 1 cm, and points map to that one.
  for (const Eigen::Vector3d& c : {c0, c1, c2}) {
    const int k = cb.quantize(c);
    EXPECT_LT((cb.centres().row(k).transpose() - c).norm(), 0.01);
  }
  EXPECT_NE(cb.quantize(c0), cb.quantize(c1));
  EXPECT_NE(cb.quantize(c1), cb.quantize(c2));
  const auto symbols = cb.quantizeRows(data);
  for (int i = 3; i < 300; ++i) EXPECT_EQ(symbols[i], symbols[i % 3]);
  // Reproducible for a seed.
  const Codebook again = Codebook::train(data, 3, 42);
  EXPECT_EQ((again.centres() - cb.centres()).norm(), 0.0);
}

TEST(CodebookTest, RejectsBadInput) {
  Eigen::MatrixXd few(2, 3);
  few.setZero();
  EXPECT_THROW(Codebook::train(few, 3, 1), Error);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(10, 2);
  nan(4, 1) = std::nan("");
  EXPECT_THROW(Codebook::train(nan, 2, 1), Error);
  const Codebook cb(Eigen::MatrixXd::Identity(2, 2));
  EXPECT_THROW(cb.quantize(Eigen::Vector3d(0, 0, 0)), Error);
  EXPECT_THROW(Codebook(Eigen::MatrixXd(0, 2)), Error);
}

}  // namespace
}  // namespace apprentice::learning
