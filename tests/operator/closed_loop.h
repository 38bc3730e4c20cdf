// The simulated operator steering the simulated arm through the firmware's teleoperation, in
// one process and in firmware time (tests/hil/sim_harness.h): the simulated board with its
// operator on the glove, started as the sim endpoint's start_operator starts it. Shared by the
// closed-loop tests and the tuning report.
#pragma once
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "firmware/core/hand_kalman.h"
#include "firmware/core/hand_tracker.h"
#include "firmware/core/params.h"
#include "wire/crc32.h"
#include "common/error.h"
#include "host/fixture/dead_zone_filter.h"
#include "host/fixture/synthetic_operator.h"
#include "host/fixture/virtual_fixture.h"
#include "proto/fixture.pb.h"
#include "sim/operator/teleoperator.h"
#include "tests/hil/sim_harness.h"

namespace apprentice::op_test {

/// The obstacle scenario's detour: a lift over a box on the first +y line.
inline std::vector<Eigen::Vector3d> obstacleDetour() {
  return {{0.40, -0.20, 0.10}, {0.40, -0.10, 0.10}, {0.40, -0.10, 0.18}, {0.40, 0.00, 0.18}, {0.40, 0.00, 0.10},
          {0.40, 0.10, 0.10},  {0.40, 0.10, 0.30},  {0.65, 0.10, 0.30},  {0.65, 0.10, 0.10}};
}

/// The firmware's hand-tracker gain for the runs: its default (teleop.filter_alpha) unless
/// a report overrides it (set_param on the arm).
inline double& filterAlpha() {
  static double alpha = fw::paramInfo(fw::Param::kTeleopFilterAlpha).default_value;
  return alpha;
}

/// The firmware's hand filter for the runs (teleop.filter: 0 the alpha-beta tracker, 1 the
/// Kalman filter) and the Kalman filter's settings (teleop.hand_accel_m_s2,
/// teleop.hand_noise_m), their defaults unless a report overrides them.
inline int& filterMode() {
  static int mode = static_cast<int>(fw::paramInfo(fw::Param::kTeleopFilter).default_value);
  return mode;
}
inline fw::HandKalman::Settings& kalmanSettings() {
  static fw::HandKalman::Settings s{fw::paramInfo(fw::Param::kTeleopHandAccel_m_s2).default_value,
                                    fw::paramInfo(fw::Param::kTeleopHandNoise_m).default_value};
  return s;
}

/// The fixture's state update for the runs: the host reference's in the kinematic loop, the
/// firmware's fixture.per_sample on the arm (a report may choose).
inline fixture::StateUpdate& stateUpdate() {
  static fixture::StateUpdate update = fixture::StateUpdate::kPerSample;
  return update;
}

struct RunSample {
  double t_s;             // since the operator started
  Eigen::Vector3d ee_m;   // the firmware's tool position (as Telemetry reports it)
  float k;                // fixturing factor
  int state;              // most probable state
  Eigen::Vector3d hand_m, seen_m, v_cmd;  // the operator's hand, what it saw, what it wanted
  double responsiveness = 1.0;            // the operator's estimate (crossover adaptation)
};

struct RunResult {
  std::vector<RunSample> samples;  // at 50 Hz from the operator's start to done
  bool done = false, timed_out = false;
  double duration_s = 0.0;
  std::vector<double> segment_start_s;
  double rms_deviation_m = 0.0;    // from the intended path
  double max_deviation_m = 0.0;
  uint32_t faults = 0;
};

/// Time from the operator turning onto segment `seg` to the first k <= 0.6 (-1 if never).
inline double kDropTime(const RunResult& r, int seg) {
  if (static_cast<int>(r.segment_start_s.size()) <= seg) return -1;
  const double t0 = r.segment_start_s[seg];
  for (const auto& s : r.samples)
    if (s.t_s >= t0 && s.k <= 0.6f) return s.t_s - t0;
  return -1;
}

/// Time from the operator turning onto segment `seg` to the first sample where the fixture
/// no longer holds the line before it: k <= 0.6 or a most probable state other than the one
/// just before the turn (-1 if never).
inline double releaseTime(const RunResult& r, int seg) {
  if (static_cast<int>(r.segment_start_s.size()) <= seg) return -1;
  const double t0 = r.segment_start_s[seg];
  int line_state = -1;
  for (const auto& s : r.samples) {
    if (s.t_s < t0) {
      line_state = s.state;
      continue;
    }
    if (s.k <= 0.6f || s.state != line_state) return s.t_s - t0;
  }
  return -1;
}

/// Largest k on segment `seg` (between its start and the next one's).
inline double maxKOn(const RunResult& r, int seg) {
  if (static_cast<int>(r.segment_start_s.size()) <= seg) return 0;
  const double t0 = r.segment_start_s[seg];
  const double t1 = static_cast<int>(r.segment_start_s.size()) > seg + 1 ? r.segment_start_s[seg + 1] : 1e9;
  double k = 0;
  for (const auto& s : r.samples)
    if (s.t_s >= t0 && s.t_s < t1) k = std::max(k, static_cast<double>(s.k));
  return k;
}

/// A harness with the firmware handshaken and the tool moved (tool down, as at home) to p.
struct ClosedLoop {
  hil::SimHarness h;
  ClosedLoop() { h.hello(); }

  void moveTo(const Eigen::Vector3d& p) {
    Eigen::Isometry3d goal = h.fw->toolPose();
    goal.translation() = p;
    h.moveTool(goal);
    h.run(300);
  }

  /// Uploads a serialized FixtureModel in 256-byte chunks; returns the last ack's detail ("" if OK).
  std::string upload(const fixture::FixtureModel& model) {
    const std::string image = model.SerializeAsString();
    const uint32_t crc = wire::crc32(reinterpret_cast<const uint8_t*>(image.data()), image.size());
    for (size_t off = 0; off < image.size(); off += 256) {
      apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
      e.which_body = apprentice_link_Envelope_model_chunk_tag;
      auto& c = e.body.model_chunk;
      c.kind = 1;
      c.total_size = static_cast<uint32_t>(image.size());
      c.total_crc32 = crc;
      c.offset = static_cast<uint32_t>(off);
      c.data.size = static_cast<pb_size_t>(std::min<size_t>(256, image.size() - off));
      std::memcpy(c.data.bytes, image.data() + off, c.data.size);
      const uint32_t seq = h.send(e);
      h.tick();
      if (!h.ackFor(seq)) return "no ack for the chunk at " + std::to_string(off);
      if (h.ackFor(seq)->result != apprentice_link_Result_RESULT_OK) return h.ackFor(seq)->detail;
    }
    return "";
  }

  void setParam(const char* name, float value) {
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_set_param_tag;
    std::strncpy(e.body.set_param.name, name, sizeof(e.body.set_param.name) - 1);
    e.body.set_param.value = value;
    const uint32_t seq = h.send(e);
    h.tick();
    if (!h.ackFor(seq) || h.ackFor(seq)->result != apprentice_link_Result_RESULT_OK)
      throw Error(std::string("set_param ") + name + " refused");
  }

  /// Teleop on (scale 1), returns "" or the refusal.
  std::string teleop(bool enable, bool use_fixture) {
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_teleop_tag;
    e.body.teleop.enable = enable;
    e.body.teleop.use_fixture = use_fixture;
    e.body.teleop.scale = 1.0f;
    const uint32_t seq = h.send(e);
    h.tick();
    if (!h.ackFor(seq)) return "no ack";
    return h.ackFor(seq)->result == apprentice_link_Result_RESULT_OK ? "" : h.ackFor(seq)->detail;
  }

  /// One teleoperated run: the operator follows `path` (seed), deviation measured from
  /// `intended`. The tool must already be at path[0] and Teleop enabled.
  RunResult run(const std::vector<Eigen::Vector3d>& path, const std::vector<Eigen::Vector3d>& intended,
                uint64_t seed, const sim::TeleoperatorOptions& options = {}) {
    h.board.startOperator(path, options, seed);
    const sim::Teleoperator* op = h.board.activeOperator();
    const uint64_t t0 = h.board.clock().micros();
    RunResult r;
    double sum2 = 0.0;
    const int max_ticks = static_cast<int>((op->timeout_s() + 1.0) * 1000);
    for (int i = 0; i < max_ticks && !op->done(); ++i) {
      h.tick();
      if (i % 20 == 0) {
        RunSample s{(h.board.clock().micros() - t0) * 1e-6, h.fw->toolPose().translation(),
                    h.fw->fixture().fixturingFactor(), h.fw->fixture().state(), op->hand_m(),
                    op->seenEe_m(), op->desiredVelocity_m_s(), op->responsiveness()};
        const double d = fixture::distanceToPath_m(intended, s.ee_m);
        sum2 += d * d;
        r.max_deviation_m = std::max(r.max_deviation_m, d);
        r.samples.push_back(s);
      }
    }
    r.done = op->done();
    r.timed_out = op->timedOut();
    r.duration_s = op->done() ? op->endTime_s() : (h.board.clock().micros() - t0) * 1e-6;
    r.segment_start_s = op->segmentStartTimes_s();
    r.rms_deviation_m = r.samples.empty() ? 0.0 : std::sqrt(sum2 / r.samples.size());
    r.faults = h.fw->faults();
    return r;
  }
};

inline fixture::Demonstration demonstration(const RunResult& r) {
  fixture::Demonstration d;
  for (const RunSample& s : r.samples) d.samples.push_back({s.ee_m, s.t_s});
  return d;
}

/// A full teleoperated run on a fresh simulated robot: tool to path[0], optional model, Teleop.
inline RunResult teleoperatedRun(const std::vector<Eigen::Vector3d>& path,
                                 const std::vector<Eigen::Vector3d>& intended, uint64_t seed,
                                 const fixture::FixtureModel* model,
                                 const sim::TeleoperatorOptions& options = {}) {
  ClosedLoop c;
  c.setParam("teleop.filter_alpha", static_cast<float>(filterAlpha()));
  c.setParam("teleop.filter", static_cast<float>(filterMode()));
  c.setParam("teleop.hand_accel_m_s2", static_cast<float>(kalmanSettings().accel_m_s2));
  c.setParam("teleop.hand_noise_m", static_cast<float>(kalmanSettings().noise_m));
  c.setParam("fixture.per_sample", stateUpdate() == fixture::StateUpdate::kPerSample ? 1.0f : 0.0f);
  c.h.board.glove().setNoise(options.glove_noise_m);
  c.moveTo(path.front());
  if (model) {
    const std::string err = c.upload(*model);
    if (!err.empty()) throw Error("model upload refused: " + err);
  }
  const std::string err = c.teleop(true, model != nullptr);
  if (!err.empty()) throw Error("teleop refused: " + err);
  return c.run(path, intended, seed, options);
}

/// The same run without the arm, for fast sweeps: the glove at 30 Hz with its white noise,
/// the firmware's mapping (its hand filter, filterMode(), capped at 0.3 m/s), the
/// host reference fixture (dead zone on the hand, as the firmware does), and an end effector
/// that integrates the output velocity exactly.
inline RunResult kinematicRun(const std::vector<Eigen::Vector3d>& path,
                              const std::vector<Eigen::Vector3d>& intended, uint64_t seed,
                              const fixture::FixtureModel* model,
                              const sim::TeleoperatorOptions& options = {}) {
  Eigen::Vector3d ee = path.front();
  sim::Teleoperator op(path, options, seed, [&] { return ee; });
  std::unique_ptr<fixture::VirtualFixture> vf;
  if (model) vf = std::make_unique<fixture::VirtualFixture>(*model, stateUpdate());
  std::mt19937_64 rng(seed * 7919 + 17);
  std::normal_distribution<double> n01;
  RunResult r;
  double sum2 = 0;
  fw::HandTracker tracker;
  fw::HandKalman kalman;
  const double dt = 1.0 / hal::kGloveRateHz;
  for (int i = 0; !op.done() && i * dt < op.timeout_s() + 1.0; ++i) {
    const double t = i * dt;
    hal::SensorPose s[hal::kGloveSensors];
    op.poseAt(t, s);
    Eigen::Vector3d h(s[0].position_m[0], s[0].position_m[1], s[0].position_m[2]);
    for (int k = 0; k < 3; ++k) h[k] += options.glove_noise_m * n01(rng);
    if (i == 0) {
      // As on the board, the hand filter has watched the resting hand for a second before
      // the operator starts (while the tool moved to the path's start).
      tracker.reset(h);
      kalman.reset(h);
      for (int j = 0; j < hal::kGloveRateHz; ++j) {
        Eigen::Vector3d rest = op.hand_m();
        for (int k = 0; k < 3; ++k) rest[k] += options.glove_noise_m * n01(rng);
        tracker.update(rest, dt, filterAlpha());
        kalman.update(rest, dt, kalmanSettings());
      }
    }
    if (i > 0) {
      Eigen::Vector3d v = filterMode() == 1 ? kalman.update(h, dt, kalmanSettings()) : tracker.update(h, dt, filterAlpha());
      if (v.norm() > 0.3) v *= 0.3 / v.norm();
      if (vf) {
        vf->observe({filterMode() == 1 ? kalman.position_m() : h, t});
        v = vf->outputVelocity(v);
      }
      ee += v * dt;
    }
    const fixture::FixtureEstimate* e = vf ? &vf->estimate() : nullptr;
    RunSample x{t, ee, e ? static_cast<float>(e->k) : 0.5f, e ? e->state : 0, op.hand_m(), op.seenEe_m(),
                op.desiredVelocity_m_s(), op.responsiveness()};
    const double d = fixture::distanceToPath_m(intended, ee);
    sum2 += d * d;
    r.max_deviation_m = std::max(r.max_deviation_m, d);
    r.samples.push_back(x);
  }
  r.done = op.done();
  r.timed_out = op.timedOut();
  r.duration_s = op.done() ? op.endTime_s() : r.samples.back().t_s;
  r.segment_start_s = op.segmentStartTimes_s();
  r.rms_deviation_m = std::sqrt(sum2 / r.samples.size());
  return r;
}

}  // namespace apprentice::op_test
