#include "host/teleop/person_teleop.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include <opencv2/highgui.hpp>

#include "common/error.h"
#include "host/fixture_robot/run_figures.h"
#include "host/fixture_robot/teleop_session.h"
#include "host/link/glove_stream.h"
#include "host/fixture_robot/teleop_setup.h"
#include "host/robot/robot.h"
#include "host/robot/sim_camera.h"
#include "host/teleop/teleop_view.h"

namespace apprentice::teleop {

namespace {

using Clock = std::chrono::steady_clock;
namespace fr = apprentice::fixture_robot;

void gripper(link::LinkClient& l, bool close) {
  link::Envelope env;
  env.mutable_gripper()->set_mode(close ? link::GripperCommand::MODE_CLOSE : link::GripperCommand::MODE_OPEN);
  if (close) env.mutable_gripper()->set_force_n(40.0f);
  fr::commandOk(l, env, close ? "gripper close" : "gripper open");
}

Eigen::Vector3d toolOf(const link::Telemetry& t) { return {t.tool().x_m(), t.tool().y_m(), t.tool().z_m()}; }

void checkOptions(const PersonTeleopOptions& o) {
  if (o.telemetry_hz < 50 || o.telemetry_hz > 1000 || 1000 % o.telemetry_hz != 0)
    throw Error("telemetry rate must be a divisor of 1000 in [50, 1000] Hz");
  if (!(o.glove_rate_hz > 0 && o.glove_rate_hz <= 200)) throw Error("glove pose rate must be in (0, 200] Hz");
  if (!(o.frame_rate_hz > 0 && o.frame_rate_hz <= 60)) throw Error("frame rate must be in (0, 60] Hz");
  if (!(o.approach_speed_m_s > 0 && o.approach_speed_m_s <= 0.5)) throw Error("approach speed must be in (0, 0.5] m/s");
  if (!(o.watchdog_ms == 0 || (o.watchdog_ms >= 20 && o.watchdog_ms <= 5000)))
    throw Error("watchdog must be 0 (leave) or in [20, 5000] ms");
  if (!(o.glove_noise_m < 0 || o.glove_noise_m <= 0.05)) throw Error("glove noise must be in [0, 0.05] m (or negative: leave it)");
}

/// Streams the hand's sensors to the simulated glove from a thread of its own, on a sim
/// endpoint connection of its own (the window's grabs frames on the other), moving the hand
/// towards its target at every pose.
class GloveSender {
 public:
  /// firmware_us: the firmware's time now (its latest telemetry).
  GloveSender(const std::string& sim_url, double rate_hz, std::mutex& mu, HandInput& hand,
              std::function<uint64_t()> firmware_us)
      : sim_(sim_url), period_(1.0 / rate_hz), mu_(mu), hand_(hand), firmware_us_(std::move(firmware_us)) {
    send();  // the first pose starts the live hand: refusals show here, before the window opens
    thread_ = std::thread([this] { loop(); });
  }
  ~GloveSender() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// The refusal or lost connection that stopped the stream, empty while it runs.
  std::string error() const {
    std::lock_guard<std::mutex> g(err_mu_);
    return error_;
  }
  sim::LiveGloveStatus status() const {
    std::lock_guard<std::mutex> g(err_mu_);
    return status_;
  }

 private:
  void send() {
    sim::SimRequest req;
    sim::LiveHandPose* p = req.mutable_live_glove()->add_poses();
    p->set_time_us(static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch()).count()));
    std::array<Eigen::Vector3d, 4> s;
    {
      std::lock_guard<std::mutex> g(mu_);
      // The hand's speed is in firmware time: a simulator slowed by a busy machine sees the
      // hand move no faster than an unhurried one would.
      const uint64_t now_us = firmware_us_();
      if (last_us_ && now_us > *last_us_) hand_.advance((now_us - *last_us_) * 1e-6);
      last_us_ = now_us;
      s = hand_.sensors_m();
    }
    for (const Eigen::Vector3d& x : s) {
      link::Pose* q = p->add_sensors();
      q->set_x_m(static_cast<float>(x.x()));
      q->set_y_m(static_cast<float>(x.y()));
      q->set_z_m(static_cast<float>(x.z()));
      q->set_qw(1.0f);
    }
    const sim::SimResponse r = sim_.request(req, 10.0);
    std::lock_guard<std::mutex> g(err_mu_);
    status_ = r.live_glove();
  }
  void loop() {
    auto next = Clock::now();
    while (!stop_) {
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_));
      std::this_thread::sleep_until(next);
      if (Clock::now() > next + std::chrono::milliseconds(200)) next = Clock::now();  // fell behind: re-anchor
      try {
        send();
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> g(err_mu_);
        error_ = std::string("the live glove: ") + e.what();
        return;
      }
    }
  }

  link::SimClient sim_;
  double period_;
  std::mutex& mu_;
  HandInput& hand_;  // advanced here, towards its target, at every pose sent
  std::function<uint64_t()> firmware_us_;
  std::optional<uint64_t> last_us_;
  std::atomic<bool> stop_{false};
  mutable std::mutex err_mu_;
  std::string error_;
  sim::LiveGloveStatus status_;
  std::thread thread_;
};

/// The window's mouse events, handed to the hand under its lock.
struct MouseContext {
  std::mutex* mu;
  HandInput* hand;
  int image_rows;
};

void onMouse(int event, int x, int y, int flags, void* user) {
  auto* c = static_cast<MouseContext*>(user);
  std::lock_guard<std::mutex> g(*c->mu);
  if (event == cv::EVENT_MOUSEMOVE) {
    if (y >= 0 && y < c->image_rows) c->hand->pointerAt(cv::Point2d(x, y));
    else c->hand->pointerLeft();
  } else if (event == cv::EVENT_MOUSEWHEEL) {
    c->hand->wheel(cv::getMouseWheelDelta(flags) / 120.0);
  }
}

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), f, a, b, c, d);
  return buf;
}

}  // namespace

void requireDisplay(const std::string& what) {
  const char* d = std::getenv("DISPLAY");
  if (!d || !*d)
    throw Error(what + " needs a display for its window and DISPLAY is not set (run it on a desktop, over ssh -X, "
                       "or under xvfb-run for scripts)");
}

fixture::FixtureRun personRun(const std::vector<link::Telemetry>& tel, const std::vector<link::GloveSample>& glove,
                              uint64_t t0, uint64_t t1, const std::optional<fixture::Scenario>& scenario,
                              bool use_fixture, double speedup) {
  fixture::FixtureRun run;
  run.set_format_version(fr::kFixtureRunFormatVersion);
  fr::addRunSamples(run, tel, glove, t0, t1, use_fixture);
  if (run.samples_size() < 2)
    throw Error("the run recorded " + std::to_string(run.samples_size()) +
                " telemetry sample(s); teleoperate for longer before quitting");
  if (scenario) {
    run.set_scenario(scenario->name);
    for (const auto& p : scenario->waypoints_m) *run.add_waypoints_m() = fr::toRunPoint(p);
    for (const auto& p : scenario->followedPath()) *run.add_followed_m() = fr::toRunPoint(p);
  } else {
    // No intended path: the tool's own start and end stand for it.
    run.set_scenario("teleop");
    for (int i : {0, run.samples_size() - 1}) {
      *run.add_waypoints_m() = run.samples(i).tool_m();
      *run.add_followed_m() = run.samples(i).tool_m();
    }
  }
  run.set_seed(0);
  run.set_fixture(use_fixture);
  run.set_start_time_us(t0);
  run.set_speedup(speedup);
  run.set_duration_s(t1 >= t0 ? (t1 - t0) * 1e-6 : 0.0);
  run.set_completed(true);
  run.set_timed_out(false);
  fr::validateFixtureRun(run, "the person's run");
  return run;
}

PersonTeleopResult runPersonTeleop(link::LinkClient& l, link::SimClient& sim, const vision::CalibratedCamera& camera,
                                   const PersonTeleopOptions& o) {
  checkOptions(o);
  requireDisplay("teleoperation by a person");
  if (!camera.base_from_camera)
    throw Error("the scene camera's calibration has no pose in the base frame (calibrate it on the table)");
  auto say = [&](const std::string& s) {
    if (o.progress) o.progress(s);
  };
  const fixture::WorkspaceBox ws = fr::readWorkspace(l);
  if (o.scenario) fixture::validateScenario(*o.scenario, "scenario " + o.scenario->name + " on this robot", ws);

  // A clean start: no simulated operator, no teleoperation, no latched fault.
  {
    sim::SimRequest stop;
    stop.set_stop_operator(true);
    sim.request(stop, 10.0);
  }
  if (o.glove_noise_m >= 0) {
    sim::SimRequest noise;
    noise.set_glove_noise_m(o.glove_noise_m);
    sim.request(noise, 10.0);
  }
  fr::setTeleop(l, false, false);
  const fr::WatchdogOverride watchdog(l, o.watchdog_ms);
  robot::Robot arm(l, o.telemetry_hz);
  // Tool down, at the followed path's start or where it is (kept inside the workspace).
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(o.hand.workspace_margin_m + 0.005);
  Eigen::Vector3d lo = ws.min_m + margin;
  lo.z() = std::max(lo.z(), o.hand.min_height_m + 0.005);
  const Eigen::Vector3d here = arm.toolPose().translation();
  say("moving the tool to its start");
  fr::readyArm(l, arm, o.model, o.scenario ? o.scenario->followedPath().front() : Eigen::Vector3d(here.cwiseMax(lo).cwiseMin(ws.max_m - margin)),
               o.approach_speed_m_s);

  // Telemetry and the glove stream, recorded from here; the trail every 50 ms of firmware time.
  std::mutex tel_mu;
  std::vector<link::Telemetry> tel;
  std::vector<Eigen::Vector3d> trail;
  uint64_t trail_us = 0;
  const int sub = l.subscribe([&](const link::Envelope& e) {
    if (!e.has_telemetry()) return;
    std::lock_guard<std::mutex> g(tel_mu);
    tel.push_back(e.telemetry());
    if (e.telemetry().motion() == link::MOTION_TELEOP && e.telemetry().time_us() >= trail_us + 50000) {
      trail_us = e.telemetry().time_us();
      trail.push_back(toolOf(e.telemetry()));
    }
  });
  const link::ScopedSubscription unsub(l, sub);
  link::GloveStream glove_stream(l, o.telemetry_hz);
  const link::GloveSample first_glove =
      [&] {
        const auto t0 = Clock::now();
        while (Clock::now() - t0 < std::chrono::seconds(10)) {
          if (auto g = l.latestGlove(); g && g->sensors_size() >= 1) return *g;
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        throw Error("no glove samples from the firmware within 10 s (has the board a glove?)");
      }();
  const Eigen::Vector3d hand_start(first_glove.sensors(0).x_m(), first_glove.sensors(0).y_m(),
                                   first_glove.sensors(0).z_m());
  const Eigen::Vector3d tool_start = toolOf(arm.telemetry());
  std::mutex hand_mu;
  HandInput hand(camera, ws, tool_start, hand_start, o.hand);
  const size_t faults_before = l.faults().size();

  const bool use_fixture = o.model != nullptr;
  GloveSender sender(sim.url(), o.glove_rate_hz, hand_mu, hand, [&l]() -> uint64_t {
    const auto t = l.latestTelemetry();
    return t ? t->time_us() : 0;
  });
  fr::setTeleop(l, true, use_fixture);
  const uint64_t t0 = arm.telemetry().time_us();

  PersonTeleopResult result;
  uint64_t t1 = t0;
  cv::Mat last_view;
  try {
    cv::namedWindow(o.window_title, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
    MouseContext mouse{&hand_mu, &hand, camera.height_px};
    cv::setMouseCallback(o.window_title, onMouse, &mouse);
    robot::SimCamera scene_camera(sim, "scene");
    say("teleoperating: move the mouse over the image to move the hand in the table plane, w/s or PageUp/PageDown "
        "or the wheel to move it up and down, space to close or open it, q or Esc to end the run");
    const auto frame_period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.frame_rate_hz));
    auto next_frame = Clock::now();
    bool closed_sent = false;
    for (;;) {
      if (Clock::now() >= next_frame) {
        next_frame = Clock::now() + frame_period;
        cv::Mat frame;
        scene_camera.grab(frame);
        if (frame.cols != camera.width_px || frame.rows != camera.height_px)
          throw Error("the scene camera sends " + std::to_string(frame.cols) + " x " + std::to_string(frame.rows) +
                      " frames; the calibration is for " + std::to_string(camera.width_px) + " x " +
                      std::to_string(camera.height_px));
        ViewContent c;
        std::optional<link::Telemetry> t = l.latestTelemetry();
        if (t) c.tool_m = toolOf(*t);
        {
          std::lock_guard<std::mutex> g(tel_mu);
          c.trail_m = trail;
        }
        bool closed;
        {
          std::lock_guard<std::mutex> g(hand_mu);
          c.target_m = hand.target_m();
          closed = hand.closed();
        }
        if (o.scenario) {
          c.intended_m = o.scenario->waypoints_m;
          c.followed_m = o.scenario->followedPath();
        }
        std::string fixture_text;
        if (use_fixture && t && static_cast<int>(t->fixture_state()) < o.model->states_size()) {
          const auto& d = o.model->states(static_cast<int>(t->fixture_state())).direction();
          if (d.size() == 3) c.fixture_direction = Eigen::Vector3d(d[0], d[1], d[2]).normalized();
          fixture_text = fmt("  fixture: state %.0f, k %.2f", t->fixture_state(), t->fixturing_factor());
        }
        if (t)
          c.status.push_back(fmt("t %.1f s  tool (%.3f, %.3f, %.3f) m", (t->time_us() - t0) * 1e-6, c.tool_m->x(),
                                 c.tool_m->y(), c.tool_m->z()) +
                             (closed ? "  hand closed" : "  hand open") + fixture_text);
        c.status.push_back("mouse: move   w/s, PgUp/PgDn, wheel: up/down   space: hand   q/Esc: quit");
        last_view = drawTeleopView(frame, camera, c);
        cv::imshow(o.window_title, last_view);
        ++result.frames_shown;
      }
      const int key = cv::waitKeyEx(5);
      bool quit = false, closed = false;
      {
        std::lock_guard<std::mutex> g(hand_mu);
        if (key >= 0) hand.key(key);
        quit = hand.quit();
        closed = hand.closed();
      }
      if (closed != closed_sent) {
        gripper(l, closed);
        closed_sent = closed;
      }
      // The window closed by its title bar also ends the run.
      if (!quit && cv::getWindowProperty(o.window_title, cv::WND_PROP_VISIBLE) < 1) quit = true;
      if (quit) break;
      if (!l.connected()) throw Error("the firmware link failed during the run");
      if (const std::string e = sender.error(); !e.empty()) throw Error(e);
      if (const auto t = l.latestTelemetry()) {
        if (t->motion() == link::MOTION_FAULT || t->motion() == link::MOTION_ESTOP)
          throw Error("the arm stopped during teleoperation (" + fr::latestFaultText(l) + ")");
        if (t->motion() != link::MOTION_TELEOP)
          throw Error("teleoperation ended during the run (motion " + link::MotionState_Name(t->motion()) + ", " +
                      fr::latestFaultText(l) + ")");
      }
    }
    t1 = arm.telemetry().time_us();
  } catch (...) {
    try {
      fr::setTeleop(l, false, false);
      cv::destroyAllWindows();
    } catch (...) {
    }
    throw;
  }
  cv::destroyAllWindows();
  cv::waitKey(1);
  fr::setTeleop(l, false, false);
  if (l.faults().size() > faults_before) throw Error("a fault during the run: " + fr::latestFaultText(l));
  l.waitTelemetry([&](const link::Telemetry& t) { return t.time_us() >= t1; }, 10.0, "telemetry past the run's end",
                  true);
  const sim::LiveGloveStatus gs = sender.status();
  result.glove_poses = gs.received();
  result.stale_poses = gs.stale();
  {
    std::lock_guard<std::mutex> g(hand_mu);
    result.hand_closures = hand.closures();
  }
  std::vector<link::Telemetry> recorded;
  {
    std::lock_guard<std::mutex> g(tel_mu);
    recorded = tel;
  }
  result.run = personRun(recorded, glove_stream.take(), t0, t1, o.scenario, use_fixture, o.speedup);
  return result;
}

}  // namespace apprentice::teleop
