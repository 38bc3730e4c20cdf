#include "sim/glove/hand_motion.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace apprentice::sim {

namespace {

void normalize(double q[4]) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) q[i] /= n;
}

// Spherical linear interpolation of unit quaternions (w, x, y, z), shortest arc.
void slerp(const double a[4], const double b_in[4], double t, double out[4]) {
  double b[4] = {b_in[0], b_in[1], b_in[2], b_in[3]};
  double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (c < 0) {
    for (double& v : b) v = -v;
    c = -c;
  }
  double wa = 1 - t, wb = t;
  if (c < 0.9995) {
    const double th = std::acos(c), s = std::sin(th);
    wa = std::sin((1 - t) * th) / s;
    wb = std::sin(t * th) / s;
  }
  for (int i = 0; i < 4; ++i) out[i] = wa * a[i] + wb * b[i];
  normalize(out);
}

// Rotates v by unit quaternion q (w, x, y, z).
void rotate(const double q[4], const double v[3], double out[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  for (int r = 0; r < 3; ++r) out[r] = R[r][0] * v[0] + R[r][1] * v[1] + R[r][2] * v[2];
}

}  // namespace

KeyframeHandMotion::KeyframeHandMotion(std::vector<HandKeyframe> frames)
    : frames_(std::move(frames)) {
  if (frames_.empty()) throw Error("hand motion: no keyframes");
  for (size_t i = 0; i < frames_.size(); ++i) {
    HandKeyframe& f = frames_[i];
    const std::string where = "hand motion: keyframe " + std::to_string(i);
    if (!std::isfinite(f.time_s) || f.time_s < 0) throw Error(where + ": time_s must be >= 0");
    if (i > 0 && !(f.time_s > frames_[i - 1].time_s))
      throw Error(where + ": time_s " + std::to_string(f.time_s) +
                  " is not after the previous keyframe's");
    for (int s = 0; s < hal::kGloveSensors; ++s) {
      hal::SensorPose& p = f.sensor[s];
      double n2 = 0;
      bool finite = true;
      for (double v : p.position_m) finite = finite && std::isfinite(v);
      for (double v : p.quaternion) {
        finite = finite && std::isfinite(v);
        n2 += v * v;
      }
      if (!finite) throw Error(where + ": sensor " + std::to_string(s) + " pose is not finite");
      if (std::abs(std::sqrt(n2) - 1.0) > 1e-3)
        throw Error(where + ": sensor " + std::to_string(s) + " quaternion is not unit");
      normalize(p.quaternion);
    }
  }
}

bool KeyframeHandMotion::poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) {
  const auto after = std::upper_bound(frames_.begin(), frames_.end(), t_s,
                                      [](double t, const HandKeyframe& f) { return t < f.time_s; });
  if (after == frames_.begin() || after == frames_.end()) {
    const HandKeyframe& f = after == frames_.begin() ? frames_.front() : frames_.back();
    std::copy(f.sensor, f.sensor + hal::kGloveSensors, out);
    return after != frames_.end() || t_s <= frames_.back().time_s;
  }
  const HandKeyframe& a = *(after - 1);
  const HandKeyframe& b = *after;
  const double u = (t_s - a.time_s) / (b.time_s - a.time_s);
  for (int s = 0; s < hal::kGloveSensors; ++s) {
    for (int k = 0; k < 3; ++k)
      out[s].position_m[k] = (1 - u) * a.sensor[s].position_m[k] + u * b.sensor[s].position_m[k];
    slerp(a.sensor[s].quaternion, b.sensor[s].quaternion, u, out[s].quaternion);
  }
  return true;
}

RestingHand::RestingHand(const hal::SensorPose pose[hal::kGloveSensors]) {
  std::copy(pose, pose + hal::kGloveSensors, pose_);
}

bool RestingHand::poseAt(double, hal::SensorPose out[hal::kGloveSensors]) {
  std::copy(pose_, pose_ + hal::kGloveSensors, out);
  return true;
}

bool BuiltInHandMotion::poseAt(double t, hal::SensorPose out[hal::kGloveSensors]) {
  constexpr double kPi = 3.14159265358979323846;
  // Back of the hand: a slow figure-eight 25 cm above the table in front of the robot.
  const double back[3] = {-0.45 + 0.10 * std::sin(2 * kPi * t / 8.0),
                          -0.05 + 0.12 * std::sin(4 * kPi * t / 8.0),
                          0.25 + 0.03 * std::sin(2 * kPi * t / 4.0)};
  // Palm down (hand z along the base -z), turning gently about the vertical.
  const double yaw = 0.3 * std::sin(2 * kPi * t / 8.0);
  double q[4] = {0.0, std::cos(yaw / 2), std::sin(yaw / 2), 0.0};  // Rz(yaw) * Rx(pi)
  normalize(q);
  // Fingertip offsets in the hand frame, closed and open; the grip opens with g in [0, 1].
  const double g = 0.5 + 0.5 * std::sin(2 * kPi * t / 4.0);
  const double closed[3][3] = {{0.06, 0.03, 0.05}, {0.09, 0.0, 0.06}, {0.07, -0.05, 0.06}};
  const double open[3][3] = {{0.05, 0.09, 0.02}, {0.17, 0.02, 0.01}, {0.14, -0.07, 0.01}};
  for (int k = 0; k < 3; ++k) out[0].position_m[k] = back[k];
  std::copy(q, q + 4, out[0].quaternion);
  for (int f = 0; f < 3; ++f) {
    double local[3], world[3];
    for (int k = 0; k < 3; ++k) local[k] = closed[f][k] + g * (open[f][k] - closed[f][k]);
    rotate(q, local, world);
    for (int k = 0; k < 3; ++k) out[f + 1].position_m[k] = back[k] + world[k];
    std::copy(q, q + 4, out[f + 1].quaternion);
  }
  return true;
}

}  // namespace apprentice::sim
