#include "firmware/core/teleoperation.h"

#include <math.h>

#include "firmware/core/ik.h"
#include "firmware/core/scheduler.h"

namespace apprentice::fw {

namespace {
constexpr double kDt_s = 1.0 / Scheduler::kTickRateHz;
/// A glove that went quiet this long (two samples missed) means no motion.
constexpr uint64_t kGloveSilence_us = 100000;
bool finite(float v) { return isfinite(v); }
}  // namespace

CommandResult Teleoperation::start(const apprentice_link_Teleop& t, const Vector6d& q_ref) {
  if (!finite(t.scale) || !finite(t.max_speed_m_s) || t.scale < 0.0f || t.scale > 10.0f ||
      t.max_speed_m_s < 0.0f || t.max_speed_m_s > 1.0f)
    return refused(apprentice_link_Result_RESULT_INVALID, "scale must be in [0, 10], max speed in [0, 1] m/s");
  if (t.use_fixture && !fixture_.loaded())
    return refused(apprentice_link_Result_RESULT_REJECTED, "no fixture model uploaded");
  scale_ = t.scale == 0.0f ? 1.0 : t.scale;
  max_speed_m_s_ = t.max_speed_m_s == 0.0f ? 0.3 : t.max_speed_m_s;
  use_fixture_ = t.use_fixture;
  Kinematics k;
  forwardKinematics(model_, q_ref, k);
  ref_ = k.tool;
  hand_valid_ = false;
  v_user_.setZero();
  fixture_.restart();
  return accepted();
}

void Teleoperation::onGlove(const hal::GloveReading& g, bool teleoperating) {
  const hal::SensorPose& hand = g.sensor[static_cast<int>(hal::GloveSensor::kBackOfHand)];
  const Eigen::Vector3d h(hand.position_m[0], hand.position_m[1], hand.position_m[2]);
  if (!h.allFinite()) return;
  // The hand filter runs on every sample, so it has settled (and knows the glove's noise)
  // when teleoperation starts; a gap in the samples starts it again.
  const bool continuous =
      filter_valid_ && g.time_us > hand_prev_us_ && g.time_us - hand_prev_us_ <= kGloveSilence_us;
  const bool kalman = params_.get(Param::kTeleopFilter) >= 0.5f;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // the hand's, as the filter has it
  if (continuous) {
    const double dt = (g.time_us - hand_prev_us_) * 1e-6;
    if (kalman) {
      HandKalman::Settings ks;
      ks.accel_m_s2 = params_.get(Param::kTeleopHandAccel_m_s2);
      ks.noise_m = params_.get(Param::kTeleopHandNoise_m);
      velocity = hand_kalman_.update(h, dt, ks);
    } else {
      velocity = hand_tracker_.update(h, dt, params_.get(Param::kTeleopFilterAlpha));
    }
  } else {
    hand_tracker_.reset(h);
    const float known = params_.get(Param::kTeleopHandNoise_m);
    hand_kalman_.reset(h, known > 0.0f ? known : 0.001);
  }
  filter_valid_ = true;
  hand_prev_us_ = g.time_us;
  if (!teleoperating) return;
  // The fixture watches the hand as the filter sees it (the raw samples with the tracker).
  const Eigen::Vector3d seen = kalman ? hand_kalman_.position_m() : h;
  if (!hand_valid_ || !continuous) {
    hand_stored_m_ = seen;
    hand_valid_ = true;
    return;
  }
  // Hand motion mapped to robot motion: the operator's desired tool velocity.
  Eigen::Vector3d v = velocity * scale_;
  const double speed = v.norm();
  if (speed > max_speed_m_s_) v *= max_speed_m_s_ / speed;
  v_user_ = v;
  v_user_us_ = g.time_us;
  if (use_fixture_) observeHand(seen);
}

void Teleoperation::observeHand(const Eigen::Vector3d& h) {
  const double dz = fixture_.loaded() ? fixture_.model().dead_zone_m : 0.02;
  const double delta = dz > 0.0 ? dz : 0.02;
  const Eigen::Vector3d moved = h - hand_stored_m_;
  const double share = moved.norm() / delta;
  if (!(share > 0.0)) return;
  const Eigen::Vector3d d = moved / moved.norm();
  const float x[3] = {static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z())};
  if (share >= 1.0) {
    // Dead zone (section 2.4.1): a new observation once the hand has moved delta.
    fixture_.observe(x);
    hand_stored_m_ = h;
  } else if (params_.get(Param::kFixturePerSample) >= 0.5f) {
    // Every glove sample (thesis 2.5: recognition at 30 Hz): the step so far, not kept.
    fixture_.preview(x, static_cast<float>(share));
  }
}

void Teleoperation::step(uint64_t now_us, const Vector6d& q_ref, Vector6d& q_next, Vector6d& qd_next) {
  Eigen::Vector3d v = now_us - v_user_us_ > kGloveSilence_us ? Eigen::Vector3d::Zero() : v_user_;
  if (use_fixture_) {
    const float in[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
    float out[3];
    fixture_.apply(in, out);
    v = Eigen::Vector3d(out[0], out[1], out[2]);
  }
  Eigen::Vector3d p = ref_.translation() + v * kDt_s;
  // The reference never leaves the workspace: it slides along its walls.
  p.x() = fmin(fmax(p.x(), params_.get(Param::kWorkspaceXMin_m)), params_.get(Param::kWorkspaceXMax_m));
  p.y() = fmin(fmax(p.y(), params_.get(Param::kWorkspaceYMin_m)), params_.get(Param::kWorkspaceYMax_m));
  p.z() = fmin(fmax(p.z(), params_.get(Param::kWorkspaceZMin_m)), params_.get(Param::kWorkspaceZMax_m));
  Eigen::Isometry3d target = ref_;
  target.translation() = p;
  Vector6d q = q_ref;
  IkOptions opt;
  opt.max_iterations = 4;
  const IkResult r = solveIk(model_, target, arm_.qMin(), arm_.qMax(), q, opt);
  if (r.position_error_m > 0.002 || r.orientation_error_rad > 0.02) {
    // Out of reach in that direction: hold and keep listening to the operator.
    q_next = q_ref;
    qd_next.setZero();
    return;
  }
  // Near a singularity (the edge of the reach, over the base) a small tool step takes a large
  // joint step: slow the step down so no joint goes past its share of the velocity limit
  // (the servo would fault on it), and keep listening, so the operator can back out. The
  // reference then follows where the slowed step really takes the tool.
  Vector6d step = q - q_ref;
  const double share = params_.get(Param::kJointVelScale);
  double slow = 1.0;
  for (int i = 0; i < kJoints; ++i) {
    const double most = share * arm_.vMax()[i] * kDt_s;
    if (fabs(step[i]) > most) slow = fmin(slow, most / fabs(step[i]));
  }
  if (slow < 1.0) {
    step *= slow;
    q = q_ref + step;
    Kinematics reached;
    forwardKinematics(model_, q, reached);
    target.translation() = reached.tool.translation();
  }
  qd_next = step / kDt_s;
  q_next = q;
  ref_ = target;
}

}  // namespace apprentice::fw
