// apprentice-firmware: the firmware "flashed" into the simulator. Parses the command line and
// runs the simulated board (sim/board): the same Firmware that would run on a board ticks at
// 1 kHz in lockstep with the Simbody world, serving the host over TCP or a pseudo-terminal,
// with the sim-only endpoint for scenes, ground truth and the simulated person.
//
//   apprentice-firmware --link tcp://127.0.0.1:0 [--sim tcp://127.0.0.1:0] [--scene S.json]
//                       [--speedup 1] [--store nv.bin] [--duration-s 0] [--viewer] [--key FILE]
//                       [--link-faults loss=0.01,flip=0.001,...]
// Prints "sim URL" on stderr and then, when ready to serve, the one line "link URL" on stdout.
#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "common/files.h"
#include "common/link_key.h"
#include "sim/board/simulated_board.h"
#include "sim/link/faulty_byte_link.h"
#include "sim/link/open_firmware_link.h"
#include "sim/link/sim_endpoint_server.h"

namespace {

volatile sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

/// The host part of tcp://HOST:PORT, or "" for another kind of link.
std::string tcpHost(const std::string& spec) {
  const std::string prefix = "tcp://";
  if (spec.rfind(prefix, 0) != 0) return "";
  const std::string rest = spec.substr(prefix.size());
  const auto colon = rest.rfind(':');
  return colon == std::string::npos ? rest : rest.substr(0, colon);
}

std::string parseEndpointHostPort(const std::string& url, uint16_t& port) {
  const std::string prefix = "tcp://";
  if (url.rfind(prefix, 0) != 0) throw apprentice::Error("--sim: expected tcp://HOST:PORT, got '" + url + "'");
  const std::string rest = url.substr(prefix.size());
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) throw apprentice::Error("--sim: missing :PORT in '" + url + "'");
  char* end = nullptr;
  const long p = std::strtol(rest.c_str() + colon + 1, &end, 10);
  if (*end != '\0' || p < 0 || p > 65535 || colon + 1 == rest.size())
    throw apprentice::Error("--sim: bad port in '" + url + "'");
  port = static_cast<uint16_t>(p);
  return rest.substr(0, colon);
}

int run(int argc, char** argv) {
  namespace sim = apprentice::sim;
  CLI::App app{"apprentice-firmware: the Apprentice firmware running on the simulated robot",
               "apprentice-firmware"};
  std::string link_spec = "tcp://127.0.0.1:0", sim_url = "tcp://127.0.0.1:0", scene_path, schema_hash_text,
              key_path, faults_spec;
  double duration_s = 0.0;
  sim::BoardOptions options;
  options.static_firmware = true;  // its RAM in .bss, as on the board
  app.add_option("--link", link_spec, "tcp://127.0.0.1:PORT (0 = any free port) or serial:pty")
      ->capture_default_str();
  app.add_option("--sim", sim_url, "sim-only endpoint (scenes, ground truth): tcp://HOST:PORT")
      ->capture_default_str();
  app.add_option("--scene", scene_path, "scene file (protobuf JSON of apprentice.sim.Scene)");
  app.add_option("--speedup", options.speedup, "simulated time per wall time; 0 runs unpaced")
      ->capture_default_str();
  app.add_option("--store", options.store_path, "file backing the non-volatile store (default: a new temp file)");
  app.add_option("--duration-s", duration_s, "exit after this much simulated time (0 = run until signalled)");
  bool no_ground_truth = false;
  app.add_flag("--no-ground-truth", no_ground_truth,
               "refuse ground-truth requests on the sim endpoint until reveal_ground_truth (perception runs)");
  app.add_flag("--viewer", options.viewer,
               "show the live simulation in Simbody's visualizer (needs a display; headless by default)");
  app.add_option("--glove-seed", options.glove_seed, "seed of the glove's sensor noise")->capture_default_str();
  app.add_option("--key", key_path,
                 "pre-shared link key file (hex, mode 0600): authenticate every frame (docs/link.md); "
                 "required to serve a non-loopback address");
  app.add_option("--link-faults", faults_spec,
                 "faults injected on the link, both ways, in firmware time: loss, flip, dup, burst (probabilities "
                 "per byte), burst_bytes, delay_s, stall_every_s, stall_s, seed; e.g. loss=0.01,seed=2");
  app.add_option("--schema-hash", schema_hash_text,
                 "for tests: act as a firmware built from a schema with this hash (hex)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!(options.speedup >= 0.0) || !(duration_s >= 0.0))
    throw apprentice::Error("--speedup and --duration-s must be >= 0");
  if (!schema_hash_text.empty()) {
    char* end = nullptr;
    options.firmware.schema_hash = static_cast<uint32_t>(std::strtoul(schema_hash_text.c_str(), &end, 16));
    if (*end != '\0') throw apprentice::Error("--schema-hash: not a hex number: " + schema_hash_text);
  }
  const std::string link_host = tcpHost(link_spec);
  if (!link_host.empty() && key_path.empty() && !apprentice::isLoopbackHost(link_host))
    throw apprentice::Error("--link " + link_spec + ": serving a non-loopback address needs --key FILE, a "
                            "pre-shared link key (docs/link.md); without one anyone who reaches the port "
                            "could drive the arm");
  const std::string sim_host_part = tcpHost(sim_url);
  if (!sim_host_part.empty() && !apprentice::isLoopbackHost(sim_host_part))
    throw apprentice::Error("--sim " + sim_url + ": the sim endpoint is not authenticated and serves a "
                            "loopback address only, e.g. tcp://127.0.0.1:0");
  if (!key_path.empty()) {
    const std::vector<uint8_t> key = apprentice::readLinkKeyFile(key_path);
    std::copy(key.begin(), key.end(), options.firmware.link_key);
    options.firmware.link_key_size = static_cast<uint8_t>(key.size());
  }
  const sim::LinkFaults faults = sim::parseLinkFaults(faults_spec);
  if (!scene_path.empty()) apprentice::readJsonFile(scene_path, options.scene);
  options.ground_truth = !no_ground_truth;

  uint16_t sim_port = 0;
  const std::string sim_host = parseEndpointHostPort(sim_url, sim_port);
  sim::SimEndpointServer endpoint(sim_host, sim_port);
  std::unique_ptr<sim::SimByteLink> link = sim::openFirmwareLink(link_spec);
  sim::FaultyByteLink* faulty = nullptr;
  if (faults.any()) {
    auto f = std::make_unique<sim::FaultyByteLink>(std::move(link), faults);
    faulty = f.get();
    link = std::move(f);
  }
  sim::SimulatedBoard board(*link, options);
  if (faulty) faulty->setClock(&board.clock());

  // stdout carries exactly one line, "link URL", once the firmware serves; the sim endpoint
  // is announced on stderr first.
  std::fprintf(stderr, "sim %s\n", endpoint.url().c_str());
  std::fflush(stderr);
  std::printf("link %s\n", link->url().c_str());
  std::fflush(stdout);
  board.run(&endpoint, &g_stop, duration_s);
  if (faulty) {
    const sim::LinkFaultCounters& c = faulty->counters();
    std::fprintf(stderr, "link faults: %llu bytes, %llu lost, %llu flipped, %llu duplicated, %llu bursts, %llu stalls\n",
                 (unsigned long long)c.bytes, (unsigned long long)c.lost, (unsigned long long)c.flipped,
                 (unsigned long long)c.duplicated, (unsigned long long)c.bursts, (unsigned long long)c.stalls);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  signal(SIGINT, onSignal);
  signal(SIGTERM, onSignal);
  signal(SIGPIPE, SIG_IGN);
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apprentice-firmware: error: %s\n", e.what());
    return 1;
  }
}
