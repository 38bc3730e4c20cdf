// link_mixed_soak: a long run of mixed work against a running firmware, to show that nothing
// grows or drifts: joint moves, gripper commands, parameter writes, status requests,
// teleoperation on and off, and telemetry at 100 Hz, for --seconds of wall time. Every
// --window-s it samples the firmware process's resident memory (/proc/PID/status VmRSS), its
// Status (faults, control overruns, link counters) and the commands' latency, and prints one
// row per window; at the end, whether memory, counters and latency stayed flat.
//   link_mixed_soak --link URL --pid PID [--seconds 3600] [--window-s 60] [--json]
// Flat means: no fault, no control overrun, no bad frame either way, no command failed; the
// resident memory of the last window within --rss-slack-kb of the second window's (the first
// is warm-up); the last window's median latency within 3x the second's plus 5 ms.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "host/link/link_client.h"

using apprentice::Error;
namespace link = apprentice::link;
using Clock = std::chrono::steady_clock;

namespace {

long rssKb(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  long value = -1;
  while (f >> key) {
    if (key == "VmRSS:") {
      f >> value;
      return value;
    }
    std::getline(f, key);
  }
  return -1;
}

struct Window {
  double wall_s = 0, firmware_s = 0;
  long rss_kb = 0;
  int commands = 0, failed = 0;
  double median_ms = 0, max_ms = 0;
  uint32_t faults = 0, overruns = 0, fw_bad = 0;
  uint64_t host_bad = 0, telemetry = 0, lost = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"link_mixed_soak: hours of mixed work against a running firmware, checked for drift"};
  std::string url;
  int pid = 0;
  double seconds = 3600, window_s = 60;
  long rss_slack_kb = 2048;
  bool as_json = false;
  app.add_option("--link", url, "link URL of the running firmware")->required();
  app.add_option("--pid", pid, "the firmware's process id (for its memory)")->required();
  app.add_option("--seconds", seconds, "wall time to run")->check(CLI::Range(10.0, 7 * 86400.0));
  app.add_option("--window-s", window_s, "wall time per sample window")->check(CLI::Range(2.0, 3600.0));
  app.add_option("--rss-slack-kb", rss_slack_kb, "allowed growth of resident memory after warm-up");
  app.add_flag("--json", as_json, "print the windows and the verdict as JSON");
  double watchdog_ms = 0;
  app.add_option("--watchdog-ms", watchdog_ms,
                 "set the firmware's watchdog first (for an unpaced firmware, whose 250 ms pass faster than "
                 "the host's heartbeats)");
  CLI11_PARSE(app, argc, argv);
  try {
    link::LinkClient client;
    client.open(url);
    if (watchdog_ms > 0) {
      link::Envelope wd;
      wd.mutable_set_param()->set_name("watchdog_ms");
      wd.mutable_set_param()->set_value(float(watchdog_ms));
      if (client.command(wd).result() != link::RESULT_OK) throw Error("the watchdog_ms parameter was refused");
    }
    link::Envelope tc;
    tc.mutable_telemetry_config()->set_telemetry_hz(100);
    if (client.command(tc).result() != link::RESULT_OK) throw Error("TelemetryConfig refused");
    const link::Telemetry start = client.waitTelemetry(
        [](const link::Telemetry& t) { return t.position_rad_size() == 6; }, 20.0, "telemetry");
    std::vector<float> home(start.position_rad().begin(), start.position_rad().end());
    const auto t0 = Clock::now();
    std::vector<Window> windows;
    Window w;
    std::vector<double> lat;
    link::HostLinkCounters last = client.counters();
    auto timed = [&](const link::Envelope& env) {
      ++w.commands;
      const auto a = Clock::now();
      try {
        const link::CommandAck ack = client.command(env, 10.0);
        lat.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
        if (ack.result() != link::RESULT_OK) ++w.failed;
        return ack;
      } catch (const Error& e) {
        ++w.failed;
        std::fprintf(stderr, "link_mixed_soak: %s\n", e.what());
        return link::CommandAck();
      }
    };
    auto wall = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    for (int round = 0; wall() < seconds; ++round) {
      // A joint move out and back, awaited in telemetry.
      for (int leg = 0; leg < 2; ++leg) {
        link::Envelope jm;
        for (int j = 0; j < 6; ++j)
          jm.mutable_joint_move()->add_position_rad(home[j] + (leg == 0 ? 0.15f * float((j + round) % 3 == 0) : 0.0f));
        const link::CommandAck a = timed(jm);
        if (a.result() != link::RESULT_OK) continue;
        try {
          client.waitTelemetry(
              [&](const link::Telemetry& t) { return t.motion_seq() == a.command_seq() && t.motion() == link::MOTION_IDLE; },
              30.0, "the move's end", true);
        } catch (const Error& e) {
          // Counted and described; the soak goes on.
          ++w.failed;
          const auto t = client.latestTelemetry();
          std::fprintf(stderr, "link_mixed_soak: %s; move seq %u, telemetry: motion %d, motion_seq %u, result %d, faults %u\n",
                       e.what(), a.command_seq(), t ? int(t->motion()) : -1, t ? t->motion_seq() : 0,
                       t ? int(t->motion_result()) : -1, t ? t->faults() : 0);
          link::Envelope stop;
          stop.mutable_stop();
          timed(stop);
        }
      }
      link::Envelope g;
      g.mutable_gripper()->set_mode(round % 2 ? link::GripperCommand::MODE_OPEN : link::GripperCommand::MODE_POSITION);
      g.mutable_gripper()->set_width_m(0.04f);
      timed(g);
      link::Envelope sp;
      sp.mutable_set_param()->set_name("telemetry_hz");
      sp.mutable_set_param()->set_value(100.0f);
      timed(sp);
      link::Envelope tp;
      tp.mutable_teleop()->set_enable(true);
      if (timed(tp).result() == link::RESULT_OK) {
        client.waitTelemetry([](const link::Telemetry& t) { return t.motion() == link::MOTION_TELEOP; }, 10.0,
                             "teleoperation", true);
        tp.mutable_teleop()->set_enable(false);
        timed(tp);
      }
      if (wall() >= window_s * double(windows.size() + 1) || wall() >= seconds) {
        const link::Status st = client.status(10.0);
        const link::HostLinkCounters c = client.counters();
        std::sort(lat.begin(), lat.end());
        w.wall_s = wall();
        w.firmware_s = double(st.time_us()) * 1e-6;
        w.rss_kb = rssKb(pid);
        w.median_ms = lat.empty() ? 0 : lat[lat.size() / 2];
        w.max_ms = lat.empty() ? 0 : lat.back();
        w.faults = st.faults();
        w.overruns = st.control_overruns();
        w.fw_bad = st.link().bad_crc() + st.link().bad_cobs() + st.link().decode_error() + st.link().tx_dropped();
        w.host_bad = c.bad_crc + c.bad_cobs + c.decode_error;
        w.telemetry = c.telemetry - last.telemetry;
        w.lost = c.seq_gaps - last.seq_gaps;
        last = c;
        windows.push_back(w);
        if (!as_json)
          std::printf("window %zu: wall %.0f s, firmware %.0f s, rss %ld kB, %d commands (%d failed), latency median "
                      "%.2f ms max %.1f ms, faults %u, overruns %u, bad frames fw %u host %llu, telemetry %llu, "
                      "lost %llu\n",
                      windows.size(), w.wall_s, w.firmware_s, w.rss_kb, w.commands, w.failed, w.median_ms, w.max_ms,
                      w.faults, w.overruns, w.fw_bad, (unsigned long long)w.host_bad,
                      (unsigned long long)w.telemetry, (unsigned long long)w.lost);
        std::fflush(stdout);
        w = Window();
        lat.clear();
      }
    }
    if (windows.size() < 3) throw Error("fewer than three windows: run longer or use shorter windows");
    const Window& ref = windows[1];
    const Window& end = windows.back();
    bool flat = end.rss_kb - ref.rss_kb <= rss_slack_kb && end.median_ms <= 3 * ref.median_ms + 5;
    int failed = 0;
    for (const Window& x : windows) {
      failed += x.failed;
      flat = flat && x.failed == 0 && x.faults == 0 && x.overruns == 0 && x.fw_bad == 0 && x.host_bad == 0 && x.lost == 0;
    }
    if (as_json) {
      std::printf("{\"windows\": [");
      for (size_t i = 0; i < windows.size(); ++i) {
        const Window& x = windows[i];
        std::printf("%s{\"wall_s\": %.1f, \"firmware_s\": %.1f, \"rss_kb\": %ld, \"commands\": %d, \"failed\": %d, "
                    "\"latency_median_ms\": %.3f, \"latency_max_ms\": %.2f, \"faults\": %u, \"control_overruns\": %u, "
                    "\"firmware_bad_frames\": %u, \"host_bad_frames\": %llu, \"telemetry\": %llu, "
                    "\"telemetry_lost\": %llu}",
                    i ? ", " : "", x.wall_s, x.firmware_s, x.rss_kb, x.commands, x.failed, x.median_ms, x.max_ms,
                    x.faults, x.overruns, x.fw_bad, (unsigned long long)x.host_bad, (unsigned long long)x.telemetry,
                    (unsigned long long)x.lost);
      }
      std::printf("], \"rss_growth_kb\": %ld, \"failed\": %d, \"flat\": %s}\n", end.rss_kb - ref.rss_kb, failed,
                  flat ? "true" : "false");
    } else {
      std::printf("rss growth after warm-up %ld kB, %d commands failed: %s\n", end.rss_kb - ref.rss_kb, failed,
                  flat ? "flat" : "NOT flat");
    }
    return flat ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "link_mixed_soak: %s\n", e.what());
    return 2;
  }
}
