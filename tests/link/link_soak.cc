// link_soak: measures the link against a running firmware (the link figures of the README).
//   link_soak --link URL [--hellos N] [--seconds S] [--hz F] [--json]
// 1. Hello round trip: N hello() exchanges, median / p99 / max wall time.
// 2. Telemetry soak: asks for F Hz telemetry, records until S seconds of *firmware* time have
//    passed, and counts lost frames two ways: gaps in the firmware's envelope seq and gaps in
//    Telemetry.time_us larger than one period.
// Start the firmware first, e.g. `apprentice-firmware --link tcp://127.0.0.1:0 --speedup 0`
// and pass the URL it prints.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "host/cli/report_output.h"
#include "host/link/link_client.h"
#include "proto/robot_report.pb.h"

using apprentice::Error;
namespace link = apprentice::link;

int main(int argc, char** argv) {
  CLI::App app{"link_soak: Hello round trip and telemetry loss against a running firmware"};
  std::string url;
  int hellos = 200;
  double seconds = 60.0, hz = 1000.0;
  bool as_json = false;
  app.add_option("--link", url, "link URL of the running firmware")->required();
  app.add_option("--hellos", hellos, "Hello exchanges to time")->check(CLI::Range(1, 100000));
  app.add_option("--seconds", seconds, "firmware time to record telemetry for, s")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--hz", hz, "telemetry rate asked for")->check(CLI::Range(1.0, 1000.0));
  app.add_flag("--json", as_json, "print the figures as JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    link::LinkClient client;
    client.open(url);
    std::vector<double> rtt_us;
    for (int i = 0; i < hellos; ++i) {
      auto t0 = std::chrono::steady_clock::now();
      client.hello();
      rtt_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
              .count());
    }
    std::sort(rtt_us.begin(), rtt_us.end());
    auto pct = [&](double p) {
      return rtt_us[std::min(rtt_us.size() - 1, size_t(p * double(rtt_us.size())))];
    };

    link::Envelope cfg;
    cfg.mutable_telemetry_config()->set_telemetry_hz(uint32_t(hz));
    const auto before = client.counters();
    client.startRecording();
    if (client.command(cfg).result() != link::RESULT_OK)
      throw Error(url + ": the firmware refused TelemetryConfig " + std::to_string(hz) + " Hz");
    const link::Telemetry first =
        client.waitTelemetry([](const link::Telemetry&) { return true; }, 10.0, "telemetry");
    const uint64_t end_us = first.time_us() + uint64_t(seconds * 1e6);
    client.waitTelemetry([&](const link::Telemetry& t) { return t.time_us() >= end_us; },
                         seconds * 100 + 30, "firmware time to reach the end of the soak");
    std::vector<link::Telemetry> rec = client.stopRecording();
    const auto after = client.counters();
    cfg.mutable_telemetry_config()->set_telemetry_hz(0);
    client.command(cfg);

    const uint64_t period_us = uint64_t(1e6 / hz + 0.5);
    uint64_t time_gaps = 0, in_window = 0;
    const link::Telemetry* prev = nullptr;
    for (const auto& t : rec) {
      if (t.time_us() < first.time_us() || t.time_us() > end_us) continue;
      ++in_window;
      if (prev && t.time_us() - prev->time_us() > period_us + period_us / 2)
        time_gaps += (t.time_us() - prev->time_us() + period_us / 2) / period_us - 1;
      prev = &t;
    }
    const uint64_t seq_gaps = after.seq_gaps - before.seq_gaps;
    const uint64_t bad = (after.bad_crc + after.bad_cobs + after.oversize + after.truncated +
                          after.decode_error) -
                         (before.bad_crc + before.bad_cobs + before.oversize +
                          before.truncated + before.decode_error);
    apprentice::robot::LinkSoakReport o;
    o.set_url(client.url());
    o.set_hello_rtt_median_us(pct(0.5));
    o.set_hello_rtt_p99_us(pct(0.99));
    o.set_hello_rtt_max_us(rtt_us.back());
    o.set_hellos(static_cast<uint32_t>(hellos));
    o.set_telemetry_hz(hz);
    o.set_firmware_seconds(seconds);
    o.set_telemetry_received(static_cast<uint32_t>(in_window));
    o.set_telemetry_expected(seconds * hz + 1);
    o.set_lost_by_seq(static_cast<uint32_t>(seq_gaps));
    o.set_lost_by_time(static_cast<uint32_t>(time_gaps));
    o.set_bad_frames(static_cast<uint32_t>(bad));
    if (as_json) {
      std::printf("%s\n", apprentice::cli::reportJson(o).c_str());
    } else {
      std::printf("link %s\n", client.url().c_str());
      std::printf("hello round trip: median %.1f us, p99 %.1f us, max %.1f us (%d hellos)\n",
                  pct(0.5), pct(0.99), rtt_us.back(), hellos);
      std::printf("telemetry %.0f Hz for %.1f s of firmware time: %llu received, "
                  "%llu lost by seq, %llu lost by time, %llu bad frames\n",
                  hz, seconds, (unsigned long long)in_window, (unsigned long long)seq_gaps,
                  (unsigned long long)time_gaps, (unsigned long long)bad);
    }
    return (seq_gaps == 0 && time_gaps == 0 && bad == 0) ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "link_soak: error: %s\n", e.what());
    return 1;
  }
}
