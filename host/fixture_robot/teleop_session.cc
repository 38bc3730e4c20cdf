#include "host/fixture_robot/teleop_session.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "common/error.h"
#include "host/link/glove_stream.h"
#include "host/fixture_robot/teleop_setup.h"
#include "host/robot/robot.h"

namespace apprentice::fixture_robot {

void validateSimRobotOptions(const SimRobotOptions& o) {
  if (!o.link_url.empty() && o.sim_url.empty())
    throw Error("--link needs --sim URL too: the run drives the simulated operator on the sim endpoint");
  if (o.link_url.empty() && !o.sim_url.empty()) throw Error("--sim needs --link URL of the same firmware");
  if (o.link_url.empty() && (!std::isfinite(o.speedup) || o.speedup <= 0 || o.speedup > 20))
    throw Error("--speedup must be in (0, 20]: teleoperation needs a paced simulator (host heartbeats are "
                "wall clock, the firmware watchdog counts firmware time)");
}

SimRobot::SimRobot(const SimRobotOptions& o) {
  validateSimRobotOptions(o);
  std::string link_url = o.link_url, sim_url = o.sim_url;
  if (link_url.empty()) {
    robot::SimProcessOptions po;
    po.speedup = o.speedup;
    if (!o.key_path.empty()) po.extra_args = {"--key", o.key_path};
    process_ = std::make_unique<robot::SimProcess>(po);
    link_url = process_->linkUrl();
    sim_url = process_->simUrl();
    speedup_ = o.speedup;
  }
  link_ = std::make_unique<link::LinkClient>(link::linkOptionsWithKey(o.key_path));
  link_->open(link_url);
  sim_ = std::make_unique<link::SimClient>(sim_url);
}

namespace {

sim::SimResponse simRequestOperator(link::SimClient& sim, bool stop) {
  sim::SimRequest r;
  if (stop) r.set_stop_operator(true);
  else r.set_get_operator(true);
  return sim.request(r, 10.0);
}

std::string faultText(link::LinkClient& l) {
  std::string s = latestFaultText(l);
  if (const auto t = l.latestTelemetry()) {
    char b[96];
    std::snprintf(b, sizeof(b), ", tool at (%.3f, %.3f, %.3f) m", t->tool().x_m(), t->tool().y_m(), t->tool().z_m());
    s += b;
  }
  return s;
}

}  // namespace

fixture::WorkspaceBox readWorkspace(link::LinkClient& l, double timeout_s) {
  fixture::WorkspaceBox b;
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    b.min_m[i] = getParam(l, std::string("ws.") + axes[i] + "_min_m", timeout_s);
    b.max_m[i] = getParam(l, std::string("ws.") + axes[i] + "_max_m", timeout_s);
  }
  return b;
}

FixtureRun runTeleoperation(link::LinkClient& l, link::SimClient& sim, const TeleopRunOptions& o) {
  if (o.telemetry_hz < 50 || o.telemetry_hz > 1000) throw Error("telemetry rate must be in [50, 1000] Hz");
  if (o.use_fixture && !o.model) throw Error("a run with the fixture needs a fixture model");
  if (!(o.poll_hz > 0 && o.poll_hz <= 100)) throw Error("operator poll rate must be in (0, 100] Hz");
  if (!(o.approach_speed_m_s > 0 && o.approach_speed_m_s <= 0.5)) throw Error("approach speed must be in (0, 0.5] m/s");
  if (!(o.watchdog_ms == 0 || (o.watchdog_ms >= 20 && o.watchdog_ms <= 5000)))
    throw Error("watchdog must be 0 (leave) or in [20, 5000] ms");
  const fixture::WorkspaceBox ws = readWorkspace(l);
  fixture::validateScenario(o.scenario, "scenario " + o.scenario.name + " on this robot", ws);
  const auto& followed = o.scenario.followedPath();

  // A clean start: no operator, no teleoperation, no latched fault.
  simRequestOperator(sim, true);
  setTeleop(l, false, false);
  const WatchdogOverride watchdog(l, o.watchdog_ms);
  robot::Robot arm(l, o.telemetry_hz);
  readyArm(l, arm, o.model, followed.front(), o.approach_speed_m_s);

  // Telemetry (>= 50 Hz) and the glove stream, recorded from here.
  std::mutex mu;
  std::vector<link::Telemetry> tel;
  const int sub = l.subscribe([&](const link::Envelope& e) {
    if (!e.has_telemetry()) return;
    std::lock_guard<std::mutex> g(mu);
    tel.push_back(e.telemetry());
  });
  const link::ScopedSubscription unsub(l, sub);
  link::GloveStream glove_stream(l, o.telemetry_hz);
  const size_t faults_before = l.faults().size();

  setTeleop(l, true, o.use_fixture);
  sim::OperatorStatus status;
  try {
    sim::SimRequest req;
    auto* so = req.mutable_start_operator();
    for (const auto& p : followed) {
      auto* v = so->add_path_m();
      v->set_x(p.x());
      v->set_y(p.y());
      v->set_z(p.z());
    }
    so->set_seed(o.seed);
    *so->mutable_options() = o.operator_options;
    status = sim.request(req, 10.0).operator_status();
    const auto t0 = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration<double>(1.0 / o.poll_hz);
    while (!status.done()) {
      std::this_thread::sleep_for(period);
      if (!l.connected()) throw Error("the firmware link failed during the run");
      if (const auto t = l.latestTelemetry()) {
        if (t->motion() == link::MOTION_FAULT || t->motion() == link::MOTION_ESTOP)
          throw Error("the arm stopped during teleoperation (" + faultText(l) + ")");
        if (t->motion() != link::MOTION_TELEOP)
          throw Error("teleoperation ended during the run (motion " + link::MotionState_Name(t->motion()) + ", " +
                      faultText(l) + ")");
      }
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > o.wall_timeout_s)
        throw Error("the operator was not done within " + std::to_string(o.wall_timeout_s) + " s of wall time");
      status = simRequestOperator(sim, false).operator_status();
    }
  } catch (...) {
    try {
      simRequestOperator(sim, true);
      setTeleop(l, false, false);
    } catch (...) {
    }
    throw;
  }
  // Telemetry up to the operator's end must have arrived before we stop recording.
  l.waitTelemetry([&](const link::Telemetry& t) { return t.time_us() >= status.end_us(); }, 10.0,
                  "telemetry past the operator's end", true);
  setTeleop(l, false, false);
  simRequestOperator(sim, true);
  if (l.faults().size() > faults_before) throw Error("a fault during the run: " + faultText(l));

  FixtureRun run;
  run.set_format_version(kFixtureRunFormatVersion);
  run.set_scenario(o.scenario.name);
  for (const auto& p : o.scenario.waypoints_m) *run.add_waypoints_m() = toRunPoint(p);
  for (const auto& p : followed) *run.add_followed_m() = toRunPoint(p);
  run.set_seed(o.seed);
  run.set_fixture(o.use_fixture);
  run.set_start_time_us(status.start_us());
  run.set_speedup(o.speedup);
  const uint64_t t0 = status.start_us(), t1 = status.end_us();
  run.set_duration_s(t1 >= t0 ? (t1 - t0) * 1e-6 : 0.0);
  run.set_completed(status.done() && !status.timed_out());
  run.set_timed_out(status.timed_out());
  for (uint64_t s : status.segment_start_us()) run.add_segment_start_s(s >= t0 ? (s - t0) * 1e-6 : 0.0);
  std::lock_guard<std::mutex> g(mu);
  addRunSamples(run, tel, glove_stream.take(), t0, t1, o.use_fixture);
  validateFixtureRun(run, "recorded run");
  return run;
}

}  // namespace apprentice::fixture_robot
