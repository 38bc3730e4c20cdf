// The firmware's virtual-fixture step against hand-computed values of eqs. 2.1 to 2.7.
#include "firmware/core/virtual_fixture.h"

#include <gtest/gtest.h>
#include <pb_encode.h>

#include <cmath>
#include <memory>
#include <vector>

#include "proto/schema_hash.h"
#include "tests/firmware/fixture_model_builders.h"

namespace apprentice::fw {
namespace {

constexpr uint32_t kHash = proto::kFixtureSchemaHash;

/// Two line states along +x and +y (tests/firmware/fixture_model_builders.h).
std::unique_ptr<apprentice_fixture_FixtureModel> twoStateModel() {
  auto m = std::make_unique<apprentice_fixture_FixtureModel>();
  testing::fillTwoStateModel(*m);
  return m;
}

TEST(VirtualFixture, FixtureOnVelocityEq21And22) {
  VirtualFixture vf;
  auto m = twoStateModel();
  m->xi = 1.0f;
  ASSERT_EQ(vf.set(*m, kHash), hal::Status::kOk);
  const float v[3] = {0.3f, 0.4f, 0.0f}, x[3] = {1, 0, 0};
  float out[3];
  vf.apply(v, out);  // before any observation: no fixture
  EXPECT_FLOAT_EQ(out[0], 0.3f);
  EXPECT_FLOAT_EQ(out[1], 0.4f);
  for (int i = 0; i < 30; ++i) vf.observe(x);
  ASSERT_EQ(vf.state(), 0);
  const float k = vf.fixturingFactor();
  // v_hat = proj * k + perp * (1 - k); v = v_hat / |v_hat| * |v|, |v| = 0.5.
  const float hx = 0.3f * k, hy = 0.4f * (1 - k), n = std::sqrt(hx * hx + hy * hy);
  vf.apply(v, out);
  EXPECT_NEAR(out[0], hx / n * 0.5f, 1e-5);
  EXPECT_NEAR(out[1], hy / n * 0.5f, 1e-5);
  EXPECT_NEAR(std::sqrt(out[0] * out[0] + out[1] * out[1]), 0.5f, 1e-5);  // speed kept
}

TEST(VirtualFixture, DecisionValueEq24) {
  VirtualFixture vf;
  ASSERT_EQ(vf.set(*twoStateModel(), kHash), hal::Status::kOk);
  const float x[3] = {0.6f, 0.8f, 0.0f};
  // gamma = 1 / (2 * 2^2) = 0.125; |x - ex|^2 = 0.16 + 0.64 = 0.8; |x - ey|^2 = 0.36 + 0.04 = 0.4
  const double f0 = 4 * std::exp(-0.125 * 0.8) - 4 * std::exp(-0.125 * 0.4) + 0.1;
  EXPECT_NEAR(vf.decision(0, x), f0, 1e-5);
  EXPECT_NEAR(vf.decision(1, x), -4 * std::exp(-0.125 * 0.8) + 4 * std::exp(-0.125 * 0.4) + 0.1, 1e-5);
}

TEST(VirtualFixture, StateProbabilityEq25) {
  VirtualFixture vf;
  ASSERT_EQ(vf.set(*twoStateModel(), kHash), hal::Status::kOk);
  const float x[3] = {0.6f, 0.8f, 0.0f};
  const double g0 = 1 / (1 + std::exp(-0.5 * vf.decision(0, x)));
  const double g1 = 1 / (1 + std::exp(-0.5 * vf.decision(1, x)));
  float p[VirtualFixture::kMaxStates];
  vf.stateGivenObservation(x, p);
  EXPECT_NEAR(p[0], g0 * (1 - g1), 1e-6);
  EXPECT_NEAR(p[1], g1 * (1 - g0), 1e-6);
}

/// The two-state model, and its observation probabilities P(x | i) of two directions.
struct VirtualFixtureTwoStates : ::testing::Test {
  VirtualFixture vf;
  const float x[3] = {0.6f, 0.8f, 0.0f}, y[3] = {1, 0, 0};
  float b1[8], b2[8];
  void SetUp() override {
    ASSERT_EQ(vf.set(*twoStateModel(), kHash), hal::Status::kOk);
    vf.stateGivenObservation(x, b1);
    vf.stateGivenObservation(y, b2);
  }
};

TEST_F(VirtualFixtureTwoStates, StateUpdateEq27AndFixturingFactor) {
  // First observation: p_i ~ pi_i b_i(x).
  vf.observe(x);
  double h0 = 0.5 * b1[0], h1 = 0.5 * b1[1];
  double p0 = h0 / (h0 + h1), p1 = h1 / (h0 + h1);
  EXPECT_NEAR(vf.probabilities()[0], p0, 1e-6);
  EXPECT_NEAR(vf.probabilities()[1], p1, 1e-6);
  EXPECT_EQ(vf.state(), p1 > p0 ? 1 : 0);
  // Second: p_i ~ b_i(y) sum_j p_j A[j][i].
  vf.observe(y);
  h0 = b2[0] * (p0 * 0.7 + p1 * 0.3);
  h1 = b2[1] * (p0 * 0.3 + p1 * 0.7);
  const double q0 = h0 / (h0 + h1);
  EXPECT_NEAR(vf.probabilities()[0], q0, 1e-6);
  EXPECT_EQ(vf.state(), 0);
  EXPECT_NEAR(vf.fixturingFactor(), std::max(0.5, q0 * 0.8), 1e-6);
  // Unsure: k never drops below 0.5 (isotropic, no fixture).
  vf.restart();
  const float mid[3] = {0.7071f, 0.7071f, 0.0f};
  vf.observe(mid);
  EXPECT_FLOAT_EQ(vf.fixturingFactor(), 0.5f);
}

TEST_F(VirtualFixtureTwoStates, WeightedStateUpdateIsAFractionOfEq27) {
  const float *bx = b1, *by = b2;
  // A weighted first observation: p_i ~ pi_i b_i(x)^w.
  vf.observe(x, 0.25f);
  double h0 = 0.5 * std::pow(bx[0], 0.25), h1 = 0.5 * std::pow(bx[1], 0.25);
  const double p0 = h0 / (h0 + h1), p1 = 1 - p0;
  EXPECT_NEAR(vf.probabilities()[0], p0, 1e-6);
  // Then p_hat_i = b_i(y)^w ((1 - w) p_i + w sum_j p_j A[j][i]).
  vf.observe(y, 0.5f);
  h0 = std::sqrt(by[0]) * (0.5 * p0 + 0.5 * (p0 * 0.7 + p1 * 0.3));
  h1 = std::sqrt(by[1]) * (0.5 * p1 + 0.5 * (p0 * 0.3 + p1 * 0.7));
  EXPECT_NEAR(vf.probabilities()[0], h0 / (h0 + h1), 1e-6);
  EXPECT_NEAR(vf.fixturingFactor(), std::max(0.5, std::max(h0, h1) / (h0 + h1) * 0.8), 1e-6);
  // Weight 1 (and anything outside (0, 1)) is the plain eq. 2.7 step.
  VirtualFixture a, b;
  ASSERT_EQ(a.set(*twoStateModel(), kHash), hal::Status::kOk);
  ASSERT_EQ(b.set(*twoStateModel(), kHash), hal::Status::kOk);
  for (const float w : {1.0f, 0.0f, 2.0f, -1.0f}) {
    a.observe(x);
    b.observe(x, w);
    EXPECT_FLOAT_EQ(a.probabilities()[0], b.probabilities()[0]) << w;
  }
}

TEST(VirtualFixture, PreviewEstimatesWithoutKeeping) {
  VirtualFixture vf, plain;
  auto m = twoStateModel();
  m->xi = 1.0f;
  ASSERT_EQ(vf.set(*m, kHash), hal::Status::kOk);
  ASSERT_EQ(plain.set(*m, kHash), hal::Status::kOk);
  const float x[3] = {1, 0, 0}, y[3] = {0, 1, 0};
  float by[8];
  vf.stateGivenObservation(y, by);
  // Before any observation a preview starts from pi, and the fixture applies it.
  vf.preview(x, 0.9f);
  EXPECT_EQ(vf.state(), 0);
  EXPECT_GT(vf.fixturingFactor(), 0.6f);
  const float v[3] = {0.1f, 0.1f, 0.0f};
  float out[3];
  vf.apply(v, out);
  EXPECT_GT(out[0], out[1]);
  for (int i = 0; i < 5; ++i) {
    vf.observe(x);
    plain.observe(x);
  }
  const double p0 = plain.probabilities()[0], p1 = plain.probabilities()[1];
  // Part way into a +y step: the weighted update from the kept p.
  vf.preview(y, 0.4f);
  const double h0 = std::pow(by[0], 0.4) * (0.6 * p0 + 0.4 * (p0 * 0.7 + p1 * 0.3));
  const double h1 = std::pow(by[1], 0.4) * (0.6 * p1 + 0.4 * (p0 * 0.3 + p1 * 0.7));
  EXPECT_NEAR(vf.probabilities()[1], h1 / (h0 + h1), 1e-5);
  EXPECT_NEAR(vf.fixturingFactor(), std::max(0.5, std::max(h0, h1) / (h0 + h1)), 1e-5);
  // ... not kept: the next observation gives what it gives without the preview.
  vf.preview(y, 0.9f);
  vf.observe(y);
  plain.observe(y);
  EXPECT_FLOAT_EQ(vf.probabilities()[0], plain.probabilities()[0]);
  EXPECT_EQ(vf.state(), plain.state());
  EXPECT_FLOAT_EQ(vf.fixturingFactor(), plain.fixturingFactor());
  // restart() forgets previews too: no fixture until the next estimate.
  vf.restart();
  vf.apply(v, out);
  EXPECT_FLOAT_EQ(out[0], 0.1f);
  EXPECT_FLOAT_EQ(out[1], 0.1f);
}

std::vector<uint8_t> encode(const apprentice_fixture_FixtureModel& m) {
  std::vector<uint8_t> buf(apprentice_fixture_FixtureModel_size);
  pb_ostream_t os = pb_ostream_from_buffer(buf.data(), buf.size());
  EXPECT_TRUE(pb_encode(&os, apprentice_fixture_FixtureModel_fields, &m));
  buf.resize(os.bytes_written);
  return buf;
}

TEST(VirtualFixture, LoadChecksTheModelAndKeepsTheOldOneOnError) {
  VirtualFixture vf;
  auto good = twoStateModel();
  auto bytes = encode(*good);
  pb_istream_t is = pb_istream_from_buffer(bytes.data(), bytes.size());
  ASSERT_EQ(vf.load(is, kHash), hal::Status::kOk);
  EXPECT_EQ(vf.states(), 2);

  auto bad = twoStateModel();
  bad->schema_hash ^= 1;  // another schema
  auto b1 = encode(*bad);
  is = pb_istream_from_buffer(b1.data(), b1.size());
  EXPECT_EQ(vf.load(is, kHash), hal::Status::kInvalid);
  bad = twoStateModel();
  bad->transition[1] = 0.5f;  // row sums to 1.2
  auto b2 = encode(*bad);
  is = pb_istream_from_buffer(b2.data(), b2.size());
  EXPECT_EQ(vf.load(is, kHash), hal::Status::kInvalid);
  bad = twoStateModel();
  bad->states[1].direction[0] = 0.5f;  // not a unit vector
  EXPECT_EQ(vf.set(*bad, kHash), hal::Status::kInvalid);
  bad = twoStateModel();
  bad->states[0].coefficients[0] = NAN;
  EXPECT_EQ(vf.set(*bad, kHash), hal::Status::kInvalid);
  // Truncated bytes do not decode.
  is = pb_istream_from_buffer(bytes.data(), bytes.size() / 2);
  EXPECT_EQ(vf.load(is, kHash), hal::Status::kInvalid);
  // The good model is still there.
  EXPECT_TRUE(vf.loaded());
  EXPECT_EQ(vf.states(), 2);
  EXPECT_FLOAT_EQ(vf.model().transition[1], 0.3f);
}

}  // namespace
}  // namespace apprentice::fw
