// The on-line part of adaptive virtual fixtures (thesis ch. 2) in fixed-size storage: the
// line states' one-vs-all RBF SVMs (eq. 2.4), their sigmoid probabilities (eq. 2.5, 2.6), the
// HMM state update (eq. 2.7), the fixturing factor k = max(0.5, p_s xi) and the fixture
// applied to the operator's velocity (eqs. 2.1, 2.2). No allocation, no exceptions.
#pragma once
#include <pb_decode.h>
#include <stdint.h>

#include "hal/status.h"
#include "proto/fixture.npb.h"

namespace apprentice::fw {

class VirtualFixture {
 public:
  static constexpr int kMaxStates = 8;
  static constexpr int kMaxSupportVectors = 256;

  /// Decodes and checks a FixtureModel from stream: schema hash, 1..8 states, unit
  /// directions, one coefficient per support vector, A rows and pi summing to 1, finite
  /// values. kInvalid (and the previous model kept) when anything is wrong.
  hal::Status load(pb_istream_t& stream, uint32_t schema_hash);
  /// Takes an already decoded model (tests, benchmarks); same checks as load().
  hal::Status set(const apprentice_fixture_FixtureModel& model, uint32_t schema_hash);
  bool loaded() const { return loaded_; }
  int states() const { return loaded_ ? static_cast<int>(model_.states_count) : 0; }
  /// Forgets the state history (p_last = 0): the next observation starts from pi.
  void restart();

  /// Eq. 2.4: SVM decision value of state i for the unit direction x.
  float decision(int i, const float x[3]) const;
  /// Eq. 2.5: P(state i | x) for every state, into p (states() entries).
  void stateGivenObservation(const float x[3], float p[kMaxStates]) const;
  /// Eq. 2.6 and 2.7: one observation (a unit motion direction, a dead-zone step) updates
  /// the state probabilities; returns the most probable state. weight in (0, 1) makes it a
  /// fraction of a step: p_hat_i = P(x | i)^w sum_j ((1 - w) [i = j] + w A_ji) p_j, and
  /// pi_i P(x | i)^w for the first; anything else is 1, eq. 2.7 exactly.
  int observe(const float x[3], float weight = 1.0f);
  /// The estimate part way through a dead-zone step (the state recognized at every glove
  /// sample): the update of observe() with weight = share of delta the hand has moved so far
  /// and x its direction, applied to state, k and probabilities() but not kept: the next
  /// observe() starts from the last observed p. Returns the most probable state.
  int preview(const float x[3], float share);

  /// Eqs. 2.1, 2.2 with the current state and k: the output velocity for v_user (m/s).
  void apply(const float v_user[3], float v_out[3]) const;

  /// The probabilities behind state() and k: the latest observe() or preview().
  const float* probabilities() const { return view_; }
  int state() const { return state_; }
  /// k = max(0.5, p_s xi); 0.5 (no fixture) before the first observation.
  float fixturingFactor() const { return k_; }
  const apprentice_fixture_FixtureModel& model() const { return model_; }

 private:
  hal::Status check(const apprentice_fixture_FixtureModel& m, uint32_t schema_hash) const;
  /// Eqs. 2.6, 2.7 (weighted) from p_ into p; false when every state is ruled out, even from pi.
  bool step(const float x[3], float weight, float p[kMaxStates]) const;
  /// state_, k_ and view_ from p.
  void estimateFrom(const float p[kMaxStates]);

  apprentice_fixture_FixtureModel model_ = apprentice_fixture_FixtureModel_init_zero;
  apprentice_fixture_FixtureModel scratch_ = apprentice_fixture_FixtureModel_init_zero;
  bool loaded_ = false;
  float gamma_ = 0.125f;  // 1 / (2 sigma^2)
  float p_[kMaxStates] = {};     // after the last observe(): p_last of eq. 2.7
  float view_[kMaxStates] = {};  // after the last observe() or preview()
  bool have_last_ = false;
  bool estimated_ = false;       // an observe() or preview() since restart()
  int state_ = 0;
  float k_ = 0.5f;
};

}  // namespace apprentice::fw
