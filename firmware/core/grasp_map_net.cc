#include "firmware/core/grasp_map_net.h"

#include <math.h>

namespace apprentice::fw {
namespace {

bool finite(float x) { return isfinite(x); }

}  // namespace

hal::Status gloveInputs(const hal::GloveReading& r, float out[9]) {
  const double* q = r.sensor[0].quaternion;
  const float qw = static_cast<float>(q[0]), qx = static_cast<float>(q[1]), qy = static_cast<float>(q[2]),
              qz = static_cast<float>(q[3]);
  const float n2 = qw * qw + qx * qx + qy * qy + qz * qz;
  if (!(n2 > 0.81f && n2 < 1.21f)) return hal::Status::kInvalid;  // NaN fails too
  const float inv = 1.0f / sqrtf(n2);
  const float w = qw * inv, x = qx * inv, y = qy * inv, z = qz * inv;
  // R (sensor to transmitter) of the unit quaternion; M = R^T.
  const float R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                         {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                         {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  float p[9];
  for (int k = 0; k < 3; ++k) {
    float d[3];
    for (int i = 0; i < 3; ++i) {
      // The difference first, in the HAL's double: positions are metres from the transmitter.
      d[i] = static_cast<float>(r.sensor[k + 1].position_m[i] - r.sensor[0].position_m[i]);
      if (!finite(d[i])) return hal::Status::kInvalid;
    }
    for (int i = 0; i < 3; ++i) p[3 * k + i] = R[0][i] * d[0] + R[1][i] * d[1] + R[2][i] * d[2];
  }
  for (int i = 0; i < 9; ++i) out[i] = p[i];
  return hal::Status::kOk;
}

hal::Status GraspMapNet::mapGlove(const hal::GloveReading& r, float object_size_m, float* q) const {
  if (!loaded_) return hal::Status::kNoData;
  float in[GraspMapNetParams::kMaxInputs] = {};
  const hal::Status s = gloveInputs(r, in);
  if (s != hal::Status::kOk) return s;
  if (params_.inputs == 10) in[9] = object_size_m;
  return forward(in, q);
}

hal::Status GraspMapNet::load(const GraspMapNetParams& p) {
  using P = GraspMapNetParams;
  if (p.inputs < 1 || p.inputs > P::kMaxInputs || p.hidden < 1 || p.hidden > P::kMaxHidden || p.joints < 1 ||
      p.joints > P::kMaxJoints)
    return hal::Status::kInvalid;
  for (int i = 0; i < p.inputs; ++i)
    if (!finite(p.input_min[i]) || !finite(p.input_max[i]) || !(p.input_min[i] < p.input_max[i]))
      return hal::Status::kInvalid;
  for (int j = 0; j < p.joints; ++j)
    if (!finite(p.joint_min_rad[j]) || !finite(p.joint_max_rad[j]) || !(p.joint_min_rad[j] < p.joint_max_rad[j]))
      return hal::Status::kInvalid;
  for (int k = 0; k < (p.inputs + 1) * p.hidden; ++k)
    if (!finite(p.hidden_weights[k])) return hal::Status::kInvalid;
  for (int k = 0; k < (p.hidden + 1) * p.joints; ++k)
    if (!finite(p.output_weights[k])) return hal::Status::kInvalid;
  if (!(p.alpha > 0.0f) || !finite(p.alpha) || !(p.beta > 0.0f) || !finite(p.beta)) return hal::Status::kInvalid;
  params_ = p;
  loaded_ = true;
  return hal::Status::kOk;
}

hal::Status GraspMapNet::forward(const float* in, float* q) const {
  if (!loaded_) return hal::Status::kNoData;
  const GraspMapNetParams& p = params_;
  float x[GraspMapNetParams::kMaxInputs];
  for (int i = 0; i < p.inputs; ++i) {
    if (!finite(in[i])) return hal::Status::kInvalid;
    x[i] = 2.0f * (in[i] - p.input_min[i]) / (p.input_max[i] - p.input_min[i]) - 1.0f;
  }
  // beta (1 - exp(-alpha s)) / (1 + exp(-alpha s)) = beta tanh(alpha s / 2), which cannot overflow.
  const float half_alpha = 0.5f * p.alpha;
  float h[GraspMapNetParams::kMaxHidden];
  for (int k = 0; k < p.hidden; ++k) {
    float s = p.hidden_weights[p.inputs * p.hidden + k];
    for (int i = 0; i < p.inputs; ++i) s += x[i] * p.hidden_weights[i * p.hidden + k];
    h[k] = p.beta * tanhf(half_alpha * s);
  }
  for (int j = 0; j < p.joints; ++j) {
    float s = p.output_weights[p.hidden * p.joints + j];
    for (int k = 0; k < p.hidden; ++k) s += h[k] * p.output_weights[k * p.joints + j];
    const float y = p.beta * tanhf(half_alpha * s);
    const float lo = p.joint_min_rad[j], hi = p.joint_max_rad[j];
    float v = lo + (y + 1.0f) * 0.5f * (hi - lo);
    if (v < lo) v = lo;
    if (v > hi) v = hi;
    q[j] = v;
  }
  return hal::Status::kOk;
}

}  // namespace apprentice::fw
