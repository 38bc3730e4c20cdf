// Fixture models for the firmware's tests, filled into the caller's storage: no allocation
// and no GoogleTest, so the host suites and the test image of the Cortex-M7 build
// (tests/target) use the same models.
#pragma once
#include <math.h>

#include "proto/fixture.npb.h"
#include "proto/schema_hash.h"

namespace apprentice::fw::testing {

/// The parts of a model of n states that are not its SVMs: the tests' kernel and sigmoid
/// widths, xi and dead zone, A with 0.7 on the diagonal and the rest shared evenly, pi uniform.
inline void setModelHeader(apprentice_fixture_FixtureModel& m, int n, float xi = 0.8f) {
  m = apprentice_fixture_FixtureModel_init_zero;
  m.schema_hash = proto::kFixtureSchemaHash;
  m.kernel_sigma = 2.0f;
  m.sigmoid_sigma = 0.5f;
  m.xi = xi;
  m.dead_zone_m = 0.02f;
  m.states_count = static_cast<pb_size_t>(n);
  m.transition_count = static_cast<pb_size_t>(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m.transition[i * n + j] = i == j ? 0.7f : 0.3f / (n - 1);
  m.initial_count = static_cast<pb_size_t>(n);
  for (int i = 0; i < n; ++i) m.initial[i] = 1.0f / n;
}

/// Line states along the n unit directions dirs, each SVM with a positive support vector on
/// its own direction and negative ones on the others.
inline void fillLineStatesModel(apprentice_fixture_FixtureModel& m, const float (*dirs)[3], int n,
                                float xi = 0.8f) {
  setModelHeader(m, n, xi);
  for (int i = 0; i < n; ++i) {
    auto& s = m.states[i];
    s.direction_count = 3;
    for (int k = 0; k < 3; ++k) s.direction[k] = dirs[i][k];
    s.coefficients_count = static_cast<pb_size_t>(n);
    s.support_vectors_count = static_cast<pb_size_t>(3 * n);
    for (int j = 0; j < n; ++j) {
      s.coefficients[j] = j == i ? 8.0f : -8.0f / (n - 1);
      for (int k = 0; k < 3; ++k) s.support_vectors[3 * j + k] = dirs[j][k];
    }
    s.bias = 0.0f;
  }
}

/// Two line states along +x and +y, each SVM +4 at its own direction and -4 at the other's,
/// bias 0.1: the model of the hand-computed checks of eqs. 2.1 to 2.7.
inline void fillTwoStateModel(apprentice_fixture_FixtureModel& m) {
  m = apprentice_fixture_FixtureModel_init_zero;
  m.schema_hash = proto::kFixtureSchemaHash;
  m.kernel_sigma = 2.0f;
  m.sigmoid_sigma = 0.5f;
  m.xi = 0.8f;
  m.dead_zone_m = 0.02f;
  m.states_count = 2;
  const float dirs[2][3] = {{1, 0, 0}, {0, 1, 0}};
  for (int i = 0; i < 2; ++i) {
    auto& s = m.states[i];
    s.direction_count = 3;
    for (int k = 0; k < 3; ++k) s.direction[k] = dirs[i][k];
    s.coefficients_count = 2;
    s.coefficients[0] = 4.0f;
    s.coefficients[1] = -4.0f;
    s.support_vectors_count = 6;
    for (int k = 0; k < 3; ++k) {
      s.support_vectors[k] = dirs[i][k];
      s.support_vectors[3 + k] = dirs[1 - i][k];
    }
    s.bias = 0.1f;
  }
  m.transition_count = 4;
  const float A[4] = {0.7f, 0.3f, 0.3f, 0.7f};
  for (int k = 0; k < 4; ++k) m.transition[k] = A[k];
  m.initial_count = 2;
  m.initial[0] = m.initial[1] = 0.5f;
}

/// The largest model the firmware takes, as the fixture-step benchmark uses it: 8 line states
/// in the xy plane with 256 support vectors each (pseudo-random in [-1, 1]^3, fixed seed).
inline void fillLargestModel(apprentice_fixture_FixtureModel& m) {
  setModelHeader(m, 8);
  uint32_t r = 12345;
  auto rnd = [&r] {
    r = r * 1664525u + 1013904223u;
    return (r >> 8) * (1.0f / 16777216.0f) * 2.0f - 1.0f;
  };
  for (int i = 0; i < 8; ++i) {
    auto& st = m.states[i];
    st.direction_count = 3;
    const float a = i * 0.7f;
    st.direction[0] = cosf(a);
    st.direction[1] = sinf(a);
    st.direction[2] = 0.0f;
    st.coefficients_count = 256;
    st.support_vectors_count = 768;
    for (int k = 0; k < 768; ++k) st.support_vectors[k] = rnd();
    for (int k = 0; k < 256; ++k) st.coefficients[k] = rnd();
    st.bias = 0.0f;
  }
}

}  // namespace apprentice::fw::testing
