// `apprentice bench link`: Hello round trip over loopback TCP and over a pty, against a raw
// loopback TCP echo of the same frame in this process (the baseline), and 1 kHz telemetry
// over a span of firmware time with every lost frame counted.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>

#include "wire/frame.h"
#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "common/error.h"
#include "host/link/framing.h"
#include "host/link/link_client.h"
#include "host/link/link_url.h"
#include "host/link/transport.h"
#include "host/robot/sim_process.h"
#include "proto/link.pb.h"
#include "proto/robot_report.pb.h"
#include "proto/schema_hash.h"

namespace apprentice::cli {
namespace {

using Clock = std::chrono::steady_clock;

/// Median and 99th percentile of round trips (us).
robot::LatencyReport latency(std::vector<double> us) {
  std::sort(us.begin(), us.end());
  robot::LatencyReport r;
  r.set_median_us(us[us.size() / 2]);
  r.set_p99_us(us[std::min(us.size() - 1, us.size() * 99 / 100)]);
  return r;
}

/// Hello -> firmware Hello round trips on a fresh raw transport, microseconds each.
std::vector<double> helloRoundTrips(const std::string& url, int n) {
  auto t = link::openTransport(link::parseLinkUrl(url), 5.0);
  link::Envelope hello;
  hello.mutable_hello()->set_protocol_version(proto::kProtocolVersion);
  hello.mutable_hello()->set_schema_hash(proto::kSchemaHash);
  hello.mutable_hello()->set_board("bench");
  wire::FrameDecoder dec;
  std::vector<double> out;
  uint8_t buf[4096];
  for (int i = 0; i < n; ++i) {
    hello.set_seq(static_cast<uint32_t>(i + 1));
    const std::string f = link::encodeFrame(hello);
    const auto t0 = Clock::now();
    t->writeAll(reinterpret_cast<const uint8_t*>(f.data()), f.size(), 5.0);
    bool got = false;
    while (!got) {
      const size_t k = t->read(buf, sizeof(buf), 5.0);
      if (k == 0) throw Error(url + ": no Hello answer within 5 s");
      for (size_t j = 0; j < k && !got; ++j) {
        if (dec.push(buf[j]) != wire::FrameEvent::kFrame) continue;
        link::Envelope e;
        got = e.ParseFromArray(dec.payload(), static_cast<int>(dec.size())) && e.has_hello();
      }
    }
    out.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  return out;
}

/// Baseline: the same frame bounced off an echo thread over loopback TCP.
std::vector<double> tcpEchoRoundTrips(int n) {
  int ls = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(a);
  if (ls < 0 || bind(ls, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 || listen(ls, 1) != 0 ||
      getsockname(ls, reinterpret_cast<sockaddr*>(&a), &len) != 0)
    throw Error("baseline: cannot listen on loopback");
  std::thread echo([ls] {
    int c = accept(ls, nullptr, nullptr);
    int one = 1;
    setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    char b[4096];
    ssize_t k;
    while ((k = read(c, b, sizeof(b))) > 0)
      if (write(c, b, static_cast<size_t>(k)) != k) break;
    close(c);
  });
  int s = socket(AF_INET, SOCK_STREAM, 0);
  int one = 1;
  setsockopt(s, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  if (connect(s, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) throw Error("baseline: connect failed");
  link::Envelope hello;
  hello.mutable_hello()->set_board("bench");
  const std::string f = link::encodeFrame(hello);
  std::vector<double> out;
  char b[4096];
  for (int i = 0; i < n; ++i) {
    const auto t0 = Clock::now();
    if (write(s, f.data(), f.size()) != static_cast<ssize_t>(f.size())) break;
    size_t got = 0;
    while (got < f.size()) {
      ssize_t k = read(s, b, sizeof(b));
      if (k <= 0) break;
      got += static_cast<size_t>(k);
    }
    out.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  close(s);
  echo.join();
  close(ls);
  return out;
}

CommandRegistrar reg([](CLI::App& root) {
  CLI::App* bench = subcommandGroup(root, "bench", "benchmarks and system evaluations");
  auto* c = bench->add_subcommand("link", "Hello round trip (TCP, pty) and 1 kHz telemetry loss");
  static bool json = false;
  static int hellos = 200;
  static double telemetry_s = 60.0;
  c->add_flag("--json", json, "print the figures as JSON");
  c->add_option("--hellos", hellos, "round trips per transport")->capture_default_str();
  c->add_option("--telemetry-s", telemetry_s, "firmware seconds of 1 kHz telemetry")->capture_default_str();
  c->callback([] {
    if (hellos < 10) throw Error("--hellos must be >= 10");
    if (!(telemetry_s > 0)) throw Error("--telemetry-s must be > 0");
    robot::LinkBenchReport o;
    std::ostringstream t;
    const robot::LatencyReport base = latency(tcpEchoRoundTrips(hellos));
    *o.mutable_baseline_tcp_echo() = base;
    t << "baseline raw TCP echo of a Hello frame: median " << base.median_us() << " us, p99 " << base.p99_us() << " us\n";
    for (const std::string spec : {"tcp://127.0.0.1:0", "serial:pty"}) {
      robot::SimProcessOptions po;
      po.link_spec = spec;
      po.speedup = 1.0;  // firmware ticks at its real 1 kHz
      robot::SimProcess sim(po);
      const bool tcp = spec.rfind("tcp", 0) == 0;
      robot::LatencyReport& s = *(tcp ? o.mutable_hello_tcp() : o.mutable_hello_pty());
      s = latency(helloRoundTrips(sim.linkUrl(), hellos));
      s.set_ratio_to_baseline(s.median_us() / base.median_us());
      t << (tcp ? "hello_tcp" : "hello_pty") << ": median " << s.median_us() << " us, p99 " << s.p99_us() << " us ("
        << s.ratio_to_baseline() << "x baseline)\n";
    }
    robot::SimProcessOptions po;
    po.speedup = 0.0;
    robot::SimProcess sim(po);
    link::LinkClient client;
    client.open(sim.linkUrl());
    link::Envelope cfg;
    cfg.mutable_telemetry_config()->set_telemetry_hz(1000);
    if (client.command(cfg).result() != link::RESULT_OK) throw Error("telemetry configuration refused");
    client.startRecording();  // before t0 is taken, so no frame of the span is missed
    const uint64_t t0 = client.waitTelemetry([](const link::Telemetry&) { return true; }, 10.0).time_us();
    const auto w0 = Clock::now();
    client.waitTelemetry([&](const link::Telemetry& x) { return x.time_us() >= t0 + telemetry_s * 1e6; },
                         telemetry_s * 20 + 30, "the telemetry span");
    const double wall = std::chrono::duration<double>(Clock::now() - w0).count();
    std::vector<link::Telemetry> rec;
    for (auto& t : client.stopRecording())
      if (t.time_us() >= t0 && t.time_us() <= t0 + static_cast<uint64_t>(telemetry_s * 1e6)) rec.push_back(t);
    uint64_t gaps = 0;
    for (size_t i = 1; i < rec.size(); ++i) gaps += rec[i].time_us() - rec[i - 1].time_us() != 1000;
    const auto st = client.status();
    robot::TelemetryLossReport& tl = *o.mutable_telemetry_1khz();
    tl.set_firmware_s(telemetry_s);
    tl.set_received(static_cast<uint32_t>(rec.size()));
    tl.set_time_gaps(static_cast<uint32_t>(gaps));
    tl.set_seq_gaps(static_cast<uint32_t>(client.counters().seq_gaps));
    tl.set_tx_dropped(st.link().tx_dropped());
    tl.set_wall_s(wall);
    t << "1 kHz telemetry: " << rec.size() << " frames over " << telemetry_s << " s of firmware time ("
      << wall << " s wall), " << gaps << " time gaps, " << client.counters().seq_gaps << " seq gaps, "
      << st.link().tx_dropped() << " dropped by the firmware";
    printReport(o, json, t.str());
  });
});

}  // namespace
}  // namespace apprentice::cli
