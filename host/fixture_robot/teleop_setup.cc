#include "host/fixture_robot/teleop_setup.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <optional>

#include "common/error.h"
#include "host/fixture_robot/run_figures.h"
#include "host/robot/model_upload.h"

namespace apprentice::fixture_robot {

void commandOk(link::LinkClient& l, const link::Envelope& env, const std::string& what) {
  const link::CommandAck a = l.command(env);
  if (a.result() != link::RESULT_OK)
    throw Error(what + " refused by the firmware: " + robot::resultName(a.result()) +
                (a.detail().empty() ? "" : " (" + a.detail() + ")"));
}

float getParam(link::LinkClient& l, const std::string& name, double timeout_s) {
  std::optional<link::ParamValue> got;
  std::mutex mu;
  std::condition_variable cv;
  const int id = l.subscribe([&](const link::Envelope& e) {
    if (!e.has_param_value() || e.param_value().name() != name) return;
    std::lock_guard<std::mutex> g(mu);
    got = e.param_value();
    cv.notify_all();
  });
  link::Envelope q;
  q.mutable_get_param()->set_name(name);
  l.send(q);
  std::unique_lock<std::mutex> lk(mu);
  const bool ok = cv.wait_for(lk, std::chrono::duration<double>(timeout_s), [&] { return got.has_value(); });
  lk.unlock();
  l.unsubscribe(id);
  if (!ok) throw Error("firmware parameter " + name + ": no answer from the firmware");
  if (!got->found()) throw Error("firmware parameter " + name + ": the firmware has no such parameter");
  return got->value();
}

void setParam(link::LinkClient& l, const std::string& name, float value) {
  link::Envelope env;
  env.mutable_set_param()->set_name(name);
  env.mutable_set_param()->set_value(value);
  env.mutable_set_param()->set_persist(false);
  commandOk(l, env, "setting " + name);
}

void setTeleop(link::LinkClient& l, bool enable, bool use_fixture) {
  link::Envelope env;
  env.mutable_teleop()->set_enable(enable);
  env.mutable_teleop()->set_scale(1.0f);
  env.mutable_teleop()->set_use_fixture(use_fixture);
  commandOk(l, env, enable ? "Teleop on" : "Teleop off");
}

std::string latestFaultText(link::LinkClient& l) {
  const auto f = l.latestFault();
  return f ? link::FaultCode_Name(f->code()) + ": " + f->detail() : std::string("no fault message");
}

WatchdogOverride::WatchdogOverride(link::LinkClient& l, double ms) : link_(l) {
  if (ms <= 0) return;
  old_ms_ = getParam(l, "watchdog_ms");
  setParam(l, "watchdog_ms", static_cast<float>(ms));
  set_ = true;
}

WatchdogOverride::~WatchdogOverride() {
  if (!set_) return;
  try {
    setParam(link_, "watchdog_ms", old_ms_);
  } catch (...) {
    // The link is gone: the firmware keeps the run's watchdog until its next start.
  }
}

void readyArm(link::LinkClient& l, robot::Robot& arm, const fixture::FixtureModel* model,
              const Eigen::Vector3d& start_m, double approach_speed_m_s) {
  if (arm.telemetry().faults() != 0) {
    link::Envelope reset;
    reset.mutable_reset();
    commandOk(l, reset, "Reset");
  }
  if (model) robot::uploadFixtureModel(l, *model);
  const Eigen::Isometry3d now = arm.toolPose();
  Eigen::Vector3d jaw = now.linear().col(1);
  if (std::hypot(jaw.x(), jaw.y()) < 0.3) jaw = Eigen::Vector3d(0, 1, 0);
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  start.linear() = robot::toolDown(jaw);
  start.translation() = start_m;
  robot::MoveOptions mo;
  mo.speed_m_s = approach_speed_m_s;
  mo.timeout_s = 120;
  arm.moveTool(start, mo);
}

void addRunSamples(fixture::FixtureRun& run, const std::vector<link::Telemetry>& tel,
                   const std::vector<link::GloveSample>& glove, uint64_t t0, uint64_t t1, bool use_fixture) {
  uint64_t last_us = 0;
  for (const auto& t : tel) {
    if (t.time_us() < t0 || t.time_us() > t1 || t.time_us() < last_us) continue;
    last_us = t.time_us();
    auto* s = run.add_samples();
    s->set_time_s((t.time_us() - t0) * 1e-6);
    *s->mutable_tool_m() = toRunPoint({t.tool().x_m(), t.tool().y_m(), t.tool().z_m()});
    if (use_fixture) {
      s->set_state(static_cast<int32_t>(t.fixture_state()));
      s->set_k(t.fixturing_factor());
      for (float p : t.state_probability()) s->add_state_probability(p);
    } else {
      s->set_state(-1);
      s->set_k(0.5);
    }
  }
  last_us = 0;
  for (const auto& g : glove) {
    if (g.time_us() < t0 || g.time_us() > t1 || g.time_us() < last_us || g.sensors_size() < 1) continue;
    last_us = g.time_us();
    auto* h = run.add_hand();
    h->set_time_s((g.time_us() - t0) * 1e-6);
    *h->mutable_hand_m() = toRunPoint({g.sensors(0).x_m(), g.sensors(0).y_m(), g.sensors(0).z_m()});
  }
}

}  // namespace apprentice::fixture_robot
