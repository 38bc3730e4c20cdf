// apprentice-firmware: the firmware core "flashed" into the simulator. The same Firmware
// object that would run on a board ticks at 1 kHz in lockstep with the Simbody world, serving
// the host over TCP or a pseudo-terminal, plus a sim-only endpoint for scenes and ground truth.
//
//   apprentice-firmware --link tcp://127.0.0.1:0 [--sim tcp://127.0.0.1:0] [--scene S.json]
//                       [--speedup 1] [--store nv.bin] [--duration-s 0]
// Prints "sim URL" on stderr and then, when ready to serve, the one line "link URL" on stdout.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "firmware/core/board_storage.h"
#include "firmware/core/firmware.h"
#include "common/error.h"
#include "common/files.h"
#include "proto/schema_hash.h"
#include "sim/link/open_firmware_link.h"
#include "sim/link/sim_endpoint_server.h"
#include "sim/operator/teleoperator.h"
#include "sim/glove/glove_samples.h"
#include "sim/board/pacer.h"
#include "sim/board/sim_board.h"

namespace {

volatile sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

/// Firmware time must never go backwards, but a scene load restarts the world's clock:
/// this clock adds the time of every earlier world.
class MonotonicSimClock final : public apprentice::hal::Clock {
 public:
  explicit MonotonicSimClock(const apprentice::sim::SimWorld& w) : world_(w) {}
  uint64_t micros() const override { return offset_us_ + world_.time_us(); }
  void worldRestarted(uint64_t old_world_time_us) { offset_us_ += old_world_time_us; }

 private:
  const apprentice::sim::SimWorld& world_;
  uint64_t offset_us_ = 0;
};

/// Plays a shared operator on the glove, so the endpoint can still ask the operator for its
/// status while the glove owns the source.
class SharedOperatorMotion final : public apprentice::sim::HandMotionSource {
 public:
  explicit SharedOperatorMotion(std::shared_ptr<apprentice::sim::Teleoperator> op) : op_(std::move(op)) {}
  bool poseAt(double t_s, apprentice::hal::SensorPose out[apprentice::hal::kGloveSensors]) override {
    return op_->poseAt(t_s, out);
  }

 private:
  std::shared_ptr<apprentice::sim::Teleoperator> op_;
};

/// A hand resting where the glove last saw it (stop_operator without a running operator).
class RestingHand final : public apprentice::sim::HandMotionSource {
 public:
  explicit RestingHand(const apprentice::sim::SimGlove& glove) {
    for (int s = 0; s < apprentice::hal::kGloveSensors; ++s) pose_[s] = glove.lastTruePose(s);
  }
  bool poseAt(double, apprentice::hal::SensorPose out[apprentice::hal::kGloveSensors]) override {
    std::copy(pose_, pose_ + apprentice::hal::kGloveSensors, out);
    return true;
  }

 private:
  apprentice::hal::SensorPose pose_[apprentice::hal::kGloveSensors];
};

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
  namespace fw = apprentice::fw;
  CLI::App app{"apprentice-firmware: the Apprentice firmware running on the simulated robot",
               "apprentice-firmware"};
  std::string link_spec = "tcp://127.0.0.1:0", sim_url = "tcp://127.0.0.1:0", scene_path, store_path;
  double speedup = 1.0, duration_s = 0.0;
  std::string schema_hash_text;
  uint64_t glove_seed = 1;
  app.add_option("--link", link_spec, "tcp://127.0.0.1:PORT (0 = any free port) or serial:pty")
      ->capture_default_str();
  app.add_option("--sim", sim_url, "sim-only endpoint (scenes, ground truth): tcp://HOST:PORT")
      ->capture_default_str();
  app.add_option("--scene", scene_path, "scene file (protobuf JSON of apprentice.sim.Scene)");
  app.add_option("--speedup", speedup, "simulated time per wall time; 0 runs unpaced")
      ->capture_default_str();
  app.add_option("--store", store_path, "file backing the non-volatile store (default: a new temp file)");
  app.add_option("--duration-s", duration_s, "exit after this much simulated time (0 = run until signalled)");
  app.add_option("--glove-seed", glove_seed, "seed of the glove's sensor noise")->capture_default_str();
  app.add_option("--schema-hash", schema_hash_text,
                 "for tests: act as a firmware built from a schema with this hash (hex)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!(speedup >= 0.0) || !(duration_s >= 0.0))
    throw apprentice::Error("--speedup and --duration-s must be >= 0");

  fw::FirmwareConfig config = fw::defaultFirmwareConfig();
  if (!schema_hash_text.empty()) {
    char* end = nullptr;
    config.schema_hash = static_cast<uint32_t>(std::strtoul(schema_hash_text.c_str(), &end, 16));
    if (*end != '\0') throw apprentice::Error("--schema-hash: not a hex number: " + schema_hash_text);
  }

  sim::Scene scene = sim::defaultScene();
  if (!scene_path.empty()) apprentice::readJsonFile(scene_path, scene);

  bool temp_store = store_path.empty();
  if (temp_store) {
    char tmpl[] = "/tmp/apprentice-nv-XXXXXX";
    int fd = mkstemp(tmpl);
    if (fd < 0) throw apprentice::Error("cannot create a temporary store file");
    close(fd);
    unlink(tmpl);  // SimNvStore creates it fresh (fully erased)
    store_path = tmpl;
  }

  sim::SimWorld world;
  world.loadScene(scene);
  MonotonicSimClock clock(world);
  sim::SimBoardOptions bopt;
  bopt.nv_store_path = store_path;
  bopt.nv_store_size = fw::StoreLayout::kMinimumSize;
  bopt.glove_seed = glove_seed;
  bopt.glove_clock = &clock;  // glove samples in firmware time, across scene loads
  sim::SimBoard board(world, bopt);

  uint16_t sim_port = 0;
  const std::string sim_host = parseEndpointHostPort(sim_url, sim_port);
  sim::SimEndpointServer endpoint(sim_host, sim_port);
  std::unique_ptr<sim::SimByteLink> link = sim::openFirmwareLink(link_spec);

  const apprentice::hal::Hal hal{clock, board.arm(), board.gripper(), board.glove(), *link,
                                 board.store(), sim::SimBoard::kBoardName};
  fw::Firmware& firmware = fw::constructBoardFirmware(hal, config);
  if (firmware.init() != apprentice::hal::Status::kOk) throw apprentice::Error("firmware init failed");

  sim::Pacer pacer(speedup);
  // The simulated operator (thesis ch. 2) on the glove, and when it started (firmware time).
  std::shared_ptr<sim::Teleoperator> op;
  bool op_on_glove = false;  // the glove plays `op` (not a recording or the built-in motion)
  uint64_t op_start_us = 0;
  auto operatorStatus = [&](sim::OperatorStatus& s) {
    if (!op) return;
    s.set_active(op->active());
    s.set_done(op->done());
    s.set_timed_out(op->timedOut());
    s.set_stopped(op->stopped());
    s.set_segment(static_cast<uint32_t>(op->segment()));
    for (double t : op->segmentStartTimes_s())
      s.add_segment_start_us(op_start_us + static_cast<uint64_t>(std::llround(t * 1e6)));
    s.set_start_us(op_start_us);
    if (op->done()) s.set_end_us(op_start_us + static_cast<uint64_t>(std::llround(op->endTime_s() * 1e6)));
    s.set_progress_m(op->progress_m());
    s.set_path_length_m(op->pathLength_m());
  };
  auto handler = [&](const sim::SimRequest& req) {
    sim::SimResponse resp;
    resp.set_ok(true);
    switch (req.body_case()) {
      case sim::SimRequest::kLoadScene: {
        const uint64_t before = world.time_us();
        world.loadScene(req.load_scene());  // throws on a bad scene: the old world stays
        clock.worldRestarted(before);
        firmware.holdCurrentPosition();
        pacer.reset();
        break;
      }
      case sim::SimRequest::kGetPoses:
      case sim::SimRequest::kGetTime:
        break;
      case sim::SimRequest::kStartOperator: {
        // Everything is checked before anything changes: a bad request leaves the glove,
        // its noise and any running operator as they were.
        const sim::StartOperator& so = req.start_operator();
        std::vector<Eigen::Vector3d> path;
        for (const auto& p : so.path_m()) path.emplace_back(p.x(), p.y(), p.z());
        const sim::TeleoperatorOptions options = sim::TeleoperatorOptions::fromProto(so.options());
        // The hand starts where the glove last saw it, so the firmware sees no jump.
        const apprentice::hal::SensorPose& hand = board.glove().lastTruePose(0);
        auto next = std::make_shared<sim::Teleoperator>(
            std::move(path), options, so.seed(),
            [&world] {
              const sim::RigidPose tcp = world.toolPose();
              return Eigen::Vector3d(tcp.position_m[0], tcp.position_m[1], tcp.position_m[2]);
            },
            Eigen::Vector3d(hand.position_m[0], hand.position_m[1], hand.position_m[2]));
        if (op) op->stop();
        board.glove().setNoise(options.glove_noise_m);
        board.glove().load(std::make_unique<SharedOperatorMotion>(next));
        op = std::move(next);
        op_on_glove = true;
        op_start_us = clock.micros();
        operatorStatus(*resp.mutable_operator_status());
        break;
      }
      case sim::SimRequest::kGetOperator:
        operatorStatus(*resp.mutable_operator_status());
        break;
      case sim::SimRequest::kStopOperator:
        // The hand rests where it is, whether the operator was playing or not.
        if (op && op_on_glove) op->stop();
        else board.glove().load(std::make_unique<RestingHand>(board.glove()));
        operatorStatus(*resp.mutable_operator_status());
        break;
      case sim::SimRequest::kPlayGlove:
        if (req.play_glove().frames_size() == 0)
          board.glove().load(nullptr);
        else  // throws on a bad recording: the glove plays on as before
          board.glove().load(std::make_unique<sim::KeyframeHandMotion>(
              sim::keyframesFromRecording(req.play_glove())));
        if (op) op->stop();  // the glove no longer plays the operator
        op_on_glove = false;
        break;
      case sim::SimRequest::kGloveNoiseM:
        board.glove().setNoise(req.glove_noise_m());
        break;
      case sim::SimRequest::BODY_NOT_SET:
        throw apprentice::Error("request without a body");
      default:
        throw apprentice::Error("request not supported by this simulator");
    }
    for (const auto& p : world.objectPoses()) *resp.add_poses() = p;
    resp.set_time_us(clock.micros());
    return resp;
  };

  // stdout carries exactly one line, "link URL", once the firmware serves; the sim endpoint
  // is announced on stderr first.
  std::fprintf(stderr, "sim %s\n", endpoint.url().c_str());
  std::fflush(stderr);
  std::printf("link %s\n", link->url().c_str());
  std::fflush(stdout);

  const uint64_t end_us = static_cast<uint64_t>(duration_s * 1e6);
  while (!g_stop) {
    endpoint.poll(handler);
    firmware.tick();
    world.step();
    if (end_us != 0 && clock.micros() >= end_us) break;
    pacer.wait(world.time_us());
  }
  if (temp_store) unlink(store_path.c_str());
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
