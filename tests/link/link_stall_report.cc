// link_stall_report: how long the arm moves after its link stalls. Against a firmware started
// with --link-faults stall_every_s=S,stall_s=D (the first stall begins at firmware time S),
// it starts a long joint move just before S, and after the stall reads the telemetry and
// faults that waited in the link: when the watchdog fault came and when the arm was at rest,
// counted from the stall's start, and how far joint 0 went after it.
//   link_stall_report --link URL --stall-every-s S [--json]
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "host/link/link_client.h"

using apprentice::Error;
namespace link = apprentice::link;

int main(int argc, char** argv) {
  CLI::App app{"link_stall_report: the arm's stop after a stall of its link"};
  std::string url;
  double stall_every_s = 6.0, stall_s = 1.0;
  bool as_json = false;
  app.add_option("--link", url, "link URL of the running firmware")->required();
  app.add_option("--stall-every-s", stall_every_s, "the firmware's stall_every_s")->check(CLI::Range(2.0, 600.0));
  app.add_option("--stall-s", stall_s, "the firmware's stall_s")->check(CLI::Range(0.3, 60.0));
  app.add_flag("--json", as_json, "print the figures as JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    link::LinkClient client;
    client.open(url);
    link::Envelope tc;
    tc.mutable_telemetry_config()->set_telemetry_hz(100);  // a second of it fits the link's queue
    if (client.command(tc).result() != link::RESULT_OK) throw Error("TelemetryConfig refused");
    client.startRecording();
    const uint64_t stall_us = uint64_t(stall_every_s * 1e6);
    const link::Telemetry before = client.waitTelemetry(
        [&](const link::Telemetry& t) { return t.time_us() + 400000 >= stall_us && t.position_rad_size() == 6; },
        stall_every_s + 10.0, "firmware time just before the stall");
    if (before.time_us() >= stall_us) throw Error("started too late: the stall has begun already");
    link::Envelope jm;
    for (int j = 0; j < 6; ++j) jm.mutable_joint_move()->add_position_rad(before.position_rad(j) + (j == 0 ? 2.5f : 0.0f));
    if (client.command(jm).result() != link::RESULT_OK) throw Error("the joint move was refused");
    // The telemetry of the stall arrives after it, all at once.
    client.waitTelemetry([&](const link::Telemetry& t) { return t.time_us() > stall_us + uint64_t(stall_s * 1e6) + 500000; },
                         stall_s + 30.0, "firmware time after the stall");
    const std::vector<link::Telemetry> rec = client.stopRecording();
    double watchdog_s = -1;
    for (const link::Fault& f : client.faults())
      if (f.code() == link::FAULT_WATCHDOG && f.time_us() >= stall_us) {
        watchdog_s = (double(f.time_us()) - double(stall_us)) * 1e-6;
        break;
      }
    double moving_at_stall = 0, q_at_stall = 0, q_end = 0, stopped_s = -1;
    for (const link::Telemetry& t : rec) {
      if (t.velocity_rad_s_size() != 6) continue;
      double vmax = 0;
      for (float v : t.velocity_rad_s()) vmax = std::max(vmax, double(std::fabs(v)));
      if (t.time_us() <= stall_us) {
        moving_at_stall = vmax;
        q_at_stall = t.position_rad(0);
      } else if (stopped_s < 0 && vmax < 0.01) {
        stopped_s = (double(t.time_us()) - double(stall_us)) * 1e-6;
      }
      q_end = t.position_rad(0);
    }
    std::printf(as_json ? "{\"stall_start_s\": %.3f, \"speed_at_stall_rad_s\": %.3f, \"watchdog_after_s\": %.3f, "
                          "\"stopped_after_s\": %.3f, \"moved_after_stall_rad\": %.3f, \"telemetry\": %zu}\n"
                        : "stall at %.3f s, moving at %.3f rad/s; watchdog fault after %.3f s, at rest after %.3f s, "
                          "joint 0 moved %.3f rad after the stall began (%zu telemetry samples)\n",
                stall_every_s, moving_at_stall, watchdog_s, stopped_s, q_end - q_at_stall, rec.size());
    return watchdog_s > 0 && stopped_s > 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "link_stall_report: %s\n", e.what());
    return 2;
  }
}
