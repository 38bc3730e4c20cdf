// link_faults_session: a scripted session of commands against a running firmware, for the
// figures of a link with faults (apprentice-firmware --link-faults ...): every command must
// complete through retries; prints how many did, their latency, the retries, the telemetry
// lost, and the faults the firmware raised (a watchdog fault means the link was silent for
// the watchdog's time while the arm moved).
//   link_faults_session --link URL [--rounds N] [--json]
// Each round: SetParam, a joint move out and back with the motion awaited in telemetry, a
// gripper command, Status. When no telemetry gets through (a frame of ~200 bytes survives 5 %
// byte loss with probability 1e-4), the arm's start is the simulator's home posture and the
// moves are given 1.5 s each instead of being awaited.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "host/link/link_client.h"

using apprentice::Error;
namespace link = apprentice::link;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  CLI::App app{"link_faults_session: a scripted session of commands over a link with faults"};
  std::string url;
  int rounds = 20;
  double retry_s = 0.1;
  bool as_json = false;
  app.add_option("--link", url, "link URL of the running firmware")->required();
  app.add_option("--rounds", rounds, "rounds of the script")->check(CLI::Range(1, 100000));
  app.add_option("--retry-s", retry_s, "wall time before a command is sent again")->check(CLI::Range(0.0, 10.0));
  app.add_flag("--json", as_json, "print the figures as JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    link::LinkClientOptions o;
    o.retry_s = retry_s;
    o.hello_timeout_s = 20.0;
    link::LinkClient client(o);
    client.open(url);
    int commands = 0, ok = 0, failed = 0;
    std::vector<double> latency_ms;
    auto timed = [&](const link::Envelope& env) {
      ++commands;
      const auto t0 = Clock::now();
      try {
        const link::CommandAck a = client.command(env, 20.0);
        latency_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        if (a.result() == link::RESULT_OK) ++ok;
        else ++failed;
        return a;
      } catch (const Error& e) {
        ++failed;
        std::fprintf(stderr, "link_faults_session: %s\n", e.what());
        return link::CommandAck();
      }
    };
    link::Envelope tc;
    tc.mutable_telemetry_config()->set_telemetry_hz(100);
    timed(tc);
    std::vector<float> home = {0.0f, -1.571f, 1.571f, -1.571f, -1.571f, 0.0f};  // the simulator's
    bool telemetry_seen = false;
    try {
      const link::Telemetry start = client.waitTelemetry(
          [](const link::Telemetry& t) { return t.position_rad_size() == 6; }, 5.0, "telemetry");
      home.assign(start.position_rad().begin(), start.position_rad().end());
      telemetry_seen = true;
    } catch (const Error&) {
      std::fprintf(stderr, "link_faults_session: no telemetry gets through; the moves are not awaited\n");
    }
    int motions_done = 0, statuses = 0;
    for (int r = 0; r < rounds; ++r) {
      link::Envelope sp;
      sp.mutable_set_param()->set_name("telemetry_hz");
      sp.mutable_set_param()->set_value(100.0f);
      timed(sp);
      for (int leg = 0; leg < 2; ++leg) {
        link::Envelope jm;
        for (int j = 0; j < 6; ++j) jm.mutable_joint_move()->add_position_rad(home[j] + (j == 0 && leg == 0 ? 0.1f : 0.0f));
        const link::CommandAck a = timed(jm);
        if (a.result() != link::RESULT_OK) continue;
        const uint32_t seq = a.command_seq();
        if (!telemetry_seen) {
          std::this_thread::sleep_for(std::chrono::milliseconds(1500));
          continue;
        }
        try {
          client.waitTelemetry(
              [&](const link::Telemetry& t) { return t.motion_seq() == seq && t.motion() == link::MOTION_IDLE; }, 30.0,
              "the joint move's end", true);
          ++motions_done;
        } catch (const Error& e) {
          std::fprintf(stderr, "link_faults_session: %s\n", e.what());
        }
      }
      link::Envelope g;
      g.mutable_gripper()->set_mode(r % 2 ? link::GripperCommand::MODE_OPEN : link::GripperCommand::MODE_POSITION);
      g.mutable_gripper()->set_width_m(0.04f);
      timed(g);
      try {
        client.status(5.0);
        ++statuses;
      } catch (const Error& e) {
        std::fprintf(stderr, "link_faults_session: %s\n", e.what());
      }
    }
    std::sort(latency_ms.begin(), latency_ms.end());
    auto pct = [&](double p) {
      return latency_ms.empty() ? 0.0 : latency_ms[std::min(latency_ms.size() - 1, size_t(p * double(latency_ms.size())))];
    };
    int watchdog = 0;
    for (const link::Fault& f : client.faults()) watchdog += f.code() == link::FAULT_WATCHDOG;
    const link::HostLinkCounters c = client.counters();
    link::Status st;  // the firmware's counters, when a Status gets through
    long fw_bad_crc = -1, fw_bad_cobs = -1;
    try {
      st = client.status(20.0);
      fw_bad_crc = st.link().bad_crc();
      fw_bad_cobs = st.link().bad_cobs();
    } catch (const Error& e) {
      std::fprintf(stderr, "link_faults_session: %s\n", e.what());
    }
    std::printf(as_json ? "{\"commands\": %d, \"ok\": %d, \"failed\": %d, \"motions_done\": %d, \"motions\": %d, "
                          "\"statuses\": %d, \"status_requests\": %d, \"latency_ms\": {\"median\": %.1f, \"p95\": %.1f, \"max\": %.1f}, "
                          "\"retries\": %llu, \"telemetry\": %llu, \"telemetry_lost\": %llu, \"host_bad_crc\": %llu, "
                          "\"host_bad_cobs\": %llu, \"firmware_bad_crc\": %ld, \"firmware_bad_cobs\": %ld, "
                          "\"faults\": %zu, \"watchdog_faults\": %d, \"telemetry_seen\": %s}\n"
                        : "commands %d, ok %d, failed %d; motions done %d of %d; status %d of %d; latency median %.1f "
                          "ms, p95 %.1f, max %.1f; retries %llu; telemetry %llu, lost %llu; host bad crc %llu, "
                          "bad cobs %llu; firmware bad crc %ld, bad cobs %ld; faults %zu, watchdog %d; telemetry seen %s\n",
                commands, ok, failed, motions_done, 2 * rounds, statuses, rounds, pct(0.5), pct(0.95),
                latency_ms.empty() ? 0.0 : latency_ms.back(), (unsigned long long)c.retries,
                (unsigned long long)c.telemetry, (unsigned long long)c.seq_gaps, (unsigned long long)c.bad_crc,
                (unsigned long long)c.bad_cobs, fw_bad_crc, fw_bad_cobs, client.faults().size(),
                watchdog, telemetry_seen ? "true" : "false");
    return failed == 0 && (!telemetry_seen || motions_done == 2 * rounds) ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "link_faults_session: %s\n", e.what());
    return 2;
  }
}
