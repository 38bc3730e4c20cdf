#include "sim/operator/teleoperator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "common/error.h"

namespace apprentice::sim {

namespace {

constexpr double kDoneRadius_m = 0.015;
constexpr double kMinSegment_m = 0.001;
constexpr size_t kMaxPathPoints = 1000;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void checkRange(const char* name, double v, double lo, double hi, bool lo_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    throw Error(std::string("operator options: ") + name + " must be in " + (lo_open ? "(" : "[") +
                num(lo) + ", " + num(hi) + "] (got " + num(v) + ")");
}


}  // namespace

TeleoperatorOptions TeleoperatorOptions::fromProto(const OperatorOptions& p) {
  TeleoperatorOptions o;
#define APPRENTICE_OPERATOR_FIELD(f) \
  if (p.has_##f()) o.f = p.f();
  APPRENTICE_OPERATOR_FIELD(speed_m_s)
  APPRENTICE_OPERATOR_FIELD(speed_variation)
  APPRENTICE_OPERATOR_FIELD(reaction_delay_s)
  APPRENTICE_OPERATOR_FIELD(correction_gain_per_s)
  APPRENTICE_OPERATOR_FIELD(lookahead_m)
  APPRENTICE_OPERATOR_FIELD(drift_m_s)
  APPRENTICE_OPERATOR_FIELD(drift_time_s)
  APPRENTICE_OPERATOR_FIELD(tremor_m)
  APPRENTICE_OPERATOR_FIELD(glove_noise_m)
  APPRENTICE_OPERATOR_FIELD(timeout_s)
  APPRENTICE_OPERATOR_FIELD(prediction)
  APPRENTICE_OPERATOR_FIELD(remnant_ratio)
  APPRENTICE_OPERATOR_FIELD(remnant_time_s)
  APPRENTICE_OPERATOR_FIELD(adaptation_time_s)
  APPRENTICE_OPERATOR_FIELD(adaptation_floor)
  APPRENTICE_OPERATOR_FIELD(adaptation_settle_s)
  APPRENTICE_OPERATOR_FIELD(end_gain_per_s)
#undef APPRENTICE_OPERATOR_FIELD
  o.validate();
  return o;
}

OperatorOptions TeleoperatorOptions::toProto() const {
  OperatorOptions p;
  p.set_speed_m_s(speed_m_s);
  p.set_speed_variation(speed_variation);
  p.set_reaction_delay_s(reaction_delay_s);
  p.set_correction_gain_per_s(correction_gain_per_s);
  p.set_lookahead_m(lookahead_m);
  p.set_drift_m_s(drift_m_s);
  p.set_drift_time_s(drift_time_s);
  p.set_tremor_m(tremor_m);
  p.set_glove_noise_m(glove_noise_m);
  p.set_timeout_s(timeout_s);
  p.set_prediction(prediction);
  p.set_remnant_ratio(remnant_ratio);
  p.set_remnant_time_s(remnant_time_s);
  p.set_adaptation_time_s(adaptation_time_s);
  p.set_adaptation_floor(adaptation_floor);
  p.set_adaptation_settle_s(adaptation_settle_s);
  p.set_end_gain_per_s(end_gain_per_s);
  return p;
}

void TeleoperatorOptions::validate() const {
  checkRange("speed_m_s", speed_m_s, 0.0, 0.5, true);
  checkRange("speed_variation", speed_variation, 0.0, 0.5, false);
  checkRange("reaction_delay_s", reaction_delay_s, 0.0, 1.0, false);
  checkRange("correction_gain_per_s", correction_gain_per_s, 0.0, 10.0, true);
  checkRange("lookahead_m", lookahead_m, 0.0, 0.25, true);
  checkRange("drift_m_s", drift_m_s, 0.0, 0.2, false);
  checkRange("drift_time_s", drift_time_s, 0.0, 20.0, true);
  checkRange("tremor_m", tremor_m, 0.0, 0.01, false);
  checkRange("glove_noise_m", glove_noise_m, 0.0, 0.05, false);
  checkRange("timeout_s", timeout_s, 0.0, 3600.0, false);
  checkRange("end_gain_per_s", end_gain_per_s, 0.0, 10.0, true);
  checkRange("prediction", prediction, 0.0, 1.0, false);
  checkRange("adaptation_time_s", adaptation_time_s, 0.0, 20.0, false);
  checkRange("adaptation_floor", adaptation_floor, 0.0, 1.0, true);
  checkRange("adaptation_settle_s", adaptation_settle_s, 0.0, 5.0, false);
  checkRange("remnant_ratio", remnant_ratio, 0.0, 2.0, false);
  checkRange("remnant_time_s", remnant_time_s, 0.0, 5.0, true);
}

void validateOperatorPath(const std::vector<Eigen::Vector3d>& path) {
  if (path.size() < 2)
    throw Error("operator path: needs at least 2 points (got " + std::to_string(path.size()) + ")");
  if (path.size() > kMaxPathPoints)
    throw Error("operator path: at most " + std::to_string(kMaxPathPoints) + " points (got " +
                std::to_string(path.size()) + ")");
  for (size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector3d& p = path[i];
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 10.0)
      throw Error("operator path: point " + std::to_string(i) + " (" + num(p.x()) + ", " + num(p.y()) +
                  ", " + num(p.z()) + ") is not finite or further than 10 m");
    if (i > 0 && (p - path[i - 1]).norm() < kMinSegment_m)
      throw Error("operator path: point " + std::to_string(i) + " repeats point " + std::to_string(i - 1) +
                  " (closer than 1 mm)");
  }
}

Eigen::Vector3d defaultHandOrigin() { return {-0.45, -0.05, 0.25}; }

Teleoperator::Teleoperator(std::vector<Eigen::Vector3d> path_m, const TeleoperatorOptions& options,
                           uint64_t seed, EePosition ee_position, const Eigen::Vector3d& hand_origin_m)
    : path_(std::move(path_m)), opt_(options), ee_(std::move(ee_position)), rng_(seed), hand_(hand_origin_m) {
  validateOperatorPath(path_);
  opt_.validate();
  if (!ee_) throw Error("operator: no end-effector position source");
  if (!hand_.allFinite()) throw Error("operator: hand origin is not finite");
  cum_.assign(1, 0.0);
  for (size_t i = 1; i < path_.size(); ++i) cum_.push_back(cum_.back() + (path_[i] - path_[i - 1]).norm());
  for (size_t i = 0; i + 1 < path_.size(); ++i) {
    const double f = std::clamp(1.0 + opt_.speed_variation * normal_(rng_), 0.5, 1.5);
    segment_speed_.push_back(opt_.speed_m_s * f);
  }
  for (int k = 0; k < 3; ++k) drift_[k] = opt_.drift_m_s * normal_(rng_);  // stationary start
  timeout_s_ = opt_.timeout_s > 0.0 ? opt_.timeout_s : 3.0 * cum_.back() / opt_.speed_m_s + 10.0;
  segment_start_s_.push_back(0.0);
}

Teleoperator::Sample Teleoperator::sampleAt(double t) const {
  if (history_.empty()) return {t, ee_(), hand_};
  if (t <= history_.front().t_s) return history_.front();
  for (size_t i = history_.size(); i-- > 0;) {
    if (history_[i].t_s <= t) {
      if (i + 1 == history_.size()) return history_[i];
      const Sample& a = history_[i];
      const Sample& b = history_[i + 1];
      const double f = (t - a.t_s) / (b.t_s - a.t_s);
      return {t, a.p + f * (b.p - a.p), a.hand + f * (b.hand - a.hand)};
    }
  }
  return history_.front();
}

Eigen::Vector3d Teleoperator::seenAt(double t) const { return sampleAt(t).p; }

void Teleoperator::adapt(double t, double dt) {
  if (opt_.adaptation_time_s <= 0.0 || dt <= 0.0) return;
  // Velocities over 0.1 s at the instant the person sees now, sideways to the segment
  // they steer along.
  const double ts = t - opt_.reaction_delay_s;
  if (history_.empty() || ts - 0.1 < history_.front().t_s) return;
  // Turning onto a new segment is not sideways motion: the person judges the response on the
  // lines, not in the turns (the EE's turn against the hand's would read as one to one).
  if (t - segment_start_s_.back() < opt_.adaptation_settle_s) return;
  const Sample a = sampleAt(ts - 0.1), b = sampleAt(ts);
  Eigen::Vector3d d = path_[segment_ + 1] - path_[segment_];
  d.normalize();
  const Eigen::Matrix3d side = Eigen::Matrix3d::Identity() - d * d.transpose();
  const Eigen::Vector3d v_ee = side * (b.p - a.p) / 0.1, v_hand = side * (b.hand - a.hand) / 0.1;
  const double forget = std::exp(-dt / opt_.adaptation_time_s);
  sxy_ = forget * sxy_ + v_ee.dot(v_hand) * dt;
  sxx_ = forget * sxx_ + v_hand.squaredNorm() * dt;
  // Until the person has felt enough sideways motion (1 cm/s over the time constant), keep
  // the last estimate.
  if (sxx_ > 1e-4 * opt_.adaptation_time_s)
    responsiveness_ = std::clamp(sxy_ / sxx_, opt_.adaptation_floor, 1.0);
}
Eigen::Vector3d Teleoperator::pointAt(double s, int* segment) const {
  const int n = static_cast<int>(path_.size()) - 1;
  int i = 0;
  while (i + 1 < n && s > cum_[i + 1]) ++i;
  if (segment) *segment = i;
  const double len = cum_[i + 1] - cum_[i];
  const double u = std::clamp(s - cum_[i], 0.0, len);
  return path_[i] + (path_[i + 1] - path_[i]) * (u / len);
}

void Teleoperator::steer(double t) {
  const int last = static_cast<int>(path_.size()) - 2;
  seen_ = seenAt(t - opt_.reaction_delay_s);
  if (opt_.prediction > 0.0 && opt_.reaction_delay_s > 0.0) {
    const Eigen::Vector3d before = seenAt(t - opt_.reaction_delay_s - 0.1);
    seen_ += (seen_ - before) * (opt_.prediction * opt_.reaction_delay_s / 0.1);
  }
  auto project = [&](int i, double& u) {  // clamped arc parameter on segment i, foot point
    const Eigen::Vector3d a = path_[i], ab = path_[i + 1] - path_[i];
    const double len = ab.norm();
    u = std::clamp((seen_ - a).dot(ab) / len, 0.0, len);
    return Eigen::Vector3d(a + ab * (u / len));
  };
  // Move on to the next segment once past the end of this one, or once near its end and
  // closer to the next one. Never back.
  double u = 0.0;
  Eigen::Vector3d foot = project(segment_, u);
  while (segment_ < last) {
    const double len = cum_[segment_ + 1] - cum_[segment_];
    const Eigen::Vector3d ab = path_[segment_ + 1] - path_[segment_];
    const double u_free = (seen_ - path_[segment_]).dot(ab) / len;
    double u_next = 0.0;
    const Eigen::Vector3d foot_next = project(segment_ + 1, u_next);
    const bool past_end = u_free >= len;
    const bool near_end = len - u <= opt_.lookahead_m;
    if (past_end || (near_end && (seen_ - foot_next).norm() < (seen_ - foot).norm())) {
      ++segment_;
      foot = foot_next;
      u = u_next;
    } else {
      break;
    }
  }
  const double s_foot = cum_[segment_] + u;
  progress_m_ = std::max(progress_m_, s_foot);
  int carrot_seg = 0;
  const Eigen::Vector3d carrot = pointAt(std::min(cum_.back(), progress_m_ + opt_.lookahead_m), &carrot_seg);
  if (carrot_seg > carrot_segment_) carrot_segment_ = carrot_seg;
  while (static_cast<int>(segment_start_s_.size()) <= carrot_segment_) segment_start_s_.push_back(t);

  if (segment_ == last && (seen_ - path_.back()).norm() < kDoneRadius_m) {
    done_ = true;
    end_s_ = t;
    v_cmd_.setZero();
    return;
  }
  Eigen::Vector3d dir = carrot - foot;
  if (dir.norm() < 1e-9) dir = path_[segment_ + 1] - path_[segment_];
  dir.normalize();
  const double remaining = cum_.back() - s_foot;
  const double speed = std::min(segment_speed_[segment_], opt_.end_gain_per_s * remaining);
  v_cmd_ = speed * dir + (opt_.correction_gain_per_s / responsiveness_) * (foot - seen_);
}

bool Teleoperator::poseAt(double t, hal::SensorPose out[hal::kGloveSensors]) {
  if (!started_) {
    started_ = true;
    t_prev_ = t;
  }
  const double dt = std::max(0.0, t - t_prev_);
  t_prev_ = std::max(t_prev_, t);
  if (active()) {
    // What the hand did since the last sample: the wanted velocity, the drift and the remnant.
    hand_ += (v_cmd_ + drift_ + (opt_.remnant_ratio * v_cmd_.norm()) * remnant_) * dt;
    const double a = std::exp(-dt / opt_.drift_time_s);
    const double b = opt_.drift_m_s * std::sqrt(std::max(0.0, 1.0 - a * a));
    for (int k = 0; k < 3; ++k) drift_[k] = a * drift_[k] + b * normal_(rng_);
    if (opt_.remnant_ratio > 0.0) {  // drawn only then: without it, a seed's hand is unchanged
      const double ar = std::exp(-dt / opt_.remnant_time_s);
      const double br = std::sqrt(std::max(0.0, 1.0 - ar * ar));
      for (int k = 0; k < 3; ++k) remnant_[k] = ar * remnant_[k] + br * normal_(rng_);
    }
  }
  history_.push_back({t, ee_(), hand_});
  const double keep_from = t - opt_.reaction_delay_s - 1.0;
  size_t drop = 0;
  while (drop + 2 < history_.size() && history_[drop + 1].t_s <= keep_from) ++drop;
  if (drop > 0) history_.erase(history_.begin(), history_.begin() + static_cast<long>(drop));
  if (active()) {
    if (t >= timeout_s_) {
      done_ = timed_out_ = true;
      end_s_ = t;
    } else {
      adapt(t, dt);
      steer(t);
    }
  }
  if (!active()) v_cmd_.setZero();

  Eigen::Vector3d back = hand_;
  for (int k = 0; k < 3; ++k) back[k] += opt_.tremor_m * normal_(rng_);
  // Palm down: the hand frame is the base frame turned by pi about x (w, x, y, z).
  const double q[4] = {0.0, 1.0, 0.0, 0.0};
  // Relaxed, half-open fingertips (thumb, index, little) in the hand frame; Rx(pi) maps
  // (x, y, z) to (x, -y, -z).
  static const double kTips[3][3] = {{0.055, 0.06, 0.035}, {0.13, 0.01, 0.035}, {0.105, -0.06, 0.035}};
  for (int k = 0; k < 3; ++k) out[0].position_m[k] = back[k];
  std::copy(q, q + 4, out[0].quaternion);
  for (int f = 0; f < 3; ++f) {
    out[f + 1].position_m[0] = back[0] + kTips[f][0];
    out[f + 1].position_m[1] = back[1] - kTips[f][1];
    out[f + 1].position_m[2] = back[2] - kTips[f][2];
    std::copy(q, q + 4, out[f + 1].quaternion);
  }
  return true;
}

}  // namespace apprentice::sim
