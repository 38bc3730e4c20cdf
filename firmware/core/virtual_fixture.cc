#include "firmware/core/virtual_fixture.h"

#include <math.h>
#include <string.h>

namespace apprentice::fw {

hal::Status VirtualFixture::check(const apprentice_fixture_FixtureModel& m, uint32_t hash) const {
  if (m.schema_hash != hash) return hal::Status::kInvalid;
  const int n = static_cast<int>(m.states_count);
  if (n < 1 || n > kMaxStates) return hal::Status::kInvalid;
  if (!(m.kernel_sigma > 0.0f) || !isfinite(m.kernel_sigma) || !(m.sigmoid_sigma > 0.0f) ||
      !isfinite(m.sigmoid_sigma) || !(m.xi >= 0.0f && m.xi <= 1.0f))
    return hal::Status::kInvalid;
  if (m.transition_count != static_cast<pb_size_t>(n * n) || m.initial_count != static_cast<pb_size_t>(n))
    return hal::Status::kInvalid;
  float pi_sum = 0.0f;
  for (int i = 0; i < n; ++i) {
    if (!(m.initial[i] >= 0.0f)) return hal::Status::kInvalid;
    pi_sum += m.initial[i];
    float row = 0.0f;
    for (int j = 0; j < n; ++j) {
      const float a = m.transition[i * n + j];
      if (!(a >= 0.0f && a <= 1.0f)) return hal::Status::kInvalid;
      row += a;
    }
    if (fabsf(row - 1.0f) > 1e-3f) return hal::Status::kInvalid;
    const auto& s = m.states[i];
    if (s.direction_count != 3) return hal::Status::kInvalid;
    const float len = sqrtf(s.direction[0] * s.direction[0] + s.direction[1] * s.direction[1] +
                            s.direction[2] * s.direction[2]);
    if (!(fabsf(len - 1.0f) < 1e-3f)) return hal::Status::kInvalid;
    if (s.coefficients_count == 0 || s.support_vectors_count != 3 * s.coefficients_count ||
        !isfinite(s.bias))
      return hal::Status::kInvalid;
    for (pb_size_t k = 0; k < s.support_vectors_count; ++k)
      if (!isfinite(s.support_vectors[k])) return hal::Status::kInvalid;
    for (pb_size_t k = 0; k < s.coefficients_count; ++k)
      if (!isfinite(s.coefficients[k])) return hal::Status::kInvalid;
  }
  if (fabsf(pi_sum - 1.0f) > 1e-3f) return hal::Status::kInvalid;
  return hal::Status::kOk;
}

hal::Status VirtualFixture::load(pb_istream_t& stream, uint32_t hash) {
  // Decode into scratch storage first, so a bad model never replaces a good one.
  scratch_ = apprentice_fixture_FixtureModel_init_zero;
  if (!pb_decode(&stream, apprentice_fixture_FixtureModel_fields, &scratch_)) return hal::Status::kInvalid;
  return set(scratch_, hash);
}

hal::Status VirtualFixture::set(const apprentice_fixture_FixtureModel& m, uint32_t hash) {
  const hal::Status s = check(m, hash);
  if (s != hal::Status::kOk) return s;
  if (&m != &model_) memcpy(&model_, &m, sizeof(model_));
  gamma_ = 1.0f / (2.0f * model_.kernel_sigma * model_.kernel_sigma);
  loaded_ = true;
  restart();
  return hal::Status::kOk;
}

void VirtualFixture::restart() {
  for (float& p : p_) p = 0.0f;
  for (float& p : view_) p = 0.0f;
  have_last_ = false;
  estimated_ = false;
  state_ = 0;
  k_ = 0.5f;
}

float VirtualFixture::decision(int i, const float x[3]) const {
  // f_i(x) = sum_k c_k K(x, x_k) + b with the RBF kernel K = exp(-gamma |x - x_k|^2).
  const auto& s = model_.states[i];
  const float* sv = s.support_vectors;
  float f = s.bias;
  for (pb_size_t k = 0; k < s.coefficients_count; ++k, sv += 3) {
    const float d0 = x[0] - sv[0], d1 = x[1] - sv[1], d2 = x[2] - sv[2];
    f += s.coefficients[k] * expf(-gamma_ * (d0 * d0 + d1 * d1 + d2 * d2));
  }
  return f;
}

void VirtualFixture::stateGivenObservation(const float x[3], float p[kMaxStates]) const {
  const int n = states();
  float g[kMaxStates];
  for (int i = 0; i < n; ++i) g[i] = 1.0f / (1.0f + expf(-model_.sigmoid_sigma * decision(i, x)));
  for (int i = 0; i < n; ++i) {
    p[i] = g[i];
    for (int j = 0; j < n; ++j)
      if (j != i) p[i] *= 1.0f - g[j];
  }
}

bool VirtualFixture::step(const float x[3], float weight, float p[kMaxStates]) const {
  const int n = states();
  const float w = weight > 0.0f && weight < 1.0f ? weight : 1.0f;
  // Eq. 2.6 with equal priors: P(x | i) is proportional to P(i | x).
  float b[kMaxStates];
  stateGivenObservation(x, b);
  if (w < 1.0f)
    for (int i = 0; i < n; ++i) b[i] = b[i] > 0.0f ? expf(w * logf(b[i])) : 0.0f;
  float sum = 0.0f;
  for (int i = 0; i < n; ++i) {
    // Eq. 2.7, A read as transitions into i: sum_j p_j^last A[j][i].
    float prior = 0.0f;
    if (!have_last_) {
      prior = model_.initial[i];
    } else {
      for (int j = 0; j < n; ++j) prior += p_[j] * model_.transition[j * n + i];
      prior = (1.0f - w) * p_[i] + w * prior;
    }
    sum += p[i] = b[i] * prior;
  }
  if (!(sum > 1e-30f)) {
    // Every state ruled out (an observation no SVM has seen): start over from pi.
    sum = 0.0f;
    for (int i = 0; i < n; ++i) sum += p[i] = b[i] * model_.initial[i];
    if (!(sum > 1e-30f)) return false;
  }
  for (int i = 0; i < n; ++i) p[i] /= sum;
  return true;
}

void VirtualFixture::estimateFrom(const float p[kMaxStates]) {
  const int n = states();
  int best = 0;
  for (int i = 0; i < n; ++i) {
    view_[i] = p[i];
    if (p[i] > p[best]) best = i;
  }
  estimated_ = true;
  state_ = best;
  const float ks = p[best] * model_.xi;
  k_ = ks > 0.5f ? ks : 0.5f;
}

int VirtualFixture::observe(const float x[3], float weight) {
  if (!loaded_) return 0;
  float p[kMaxStates];
  if (!step(x, weight, p)) {
    restart();
    return state_;
  }
  for (int i = 0; i < states(); ++i) p_[i] = p[i];
  have_last_ = true;
  estimateFrom(p_);
  return state_;
}

int VirtualFixture::preview(const float x[3], float share) {
  if (!loaded_) return 0;
  float p[kMaxStates];
  if (step(x, share, p)) estimateFrom(p);
  return state_;
}

void VirtualFixture::apply(const float v[3], float out[3]) const {
  const float speed = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!loaded_ || !estimated_ || speed < 1e-9f) {
    for (int i = 0; i < 3; ++i) out[i] = v[i];
    return;
  }
  const float* d = model_.states[state_].direction;
  const float along = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
  float hat[3], norm2 = 0.0f;
  for (int i = 0; i < 3; ++i) {
    const float proj = along * d[i];
    hat[i] = proj * k_ + (v[i] - proj) * (1.0f - k_);  // eq. 2.1
    norm2 += hat[i] * hat[i];
  }
  const float norm = sqrtf(norm2);
  if (norm < 1e-12f) {
    for (int i = 0; i < 3; ++i) out[i] = 0.0f;
    return;
  }
  for (int i = 0; i < 3; ++i) out[i] = hat[i] / norm * speed;  // eq. 2.2
}

}  // namespace apprentice::fw
