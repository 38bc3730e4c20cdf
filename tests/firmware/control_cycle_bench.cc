// Firmware control-cycle cost on this machine (Google Benchmark).
//   firmware_bench --benchmark_repetitions=1
// BM_ControlCycle_CartesianMove: one Firmware::tick() while a straight-line Cartesian move
// runs, i.e. link poll + DLS IK + gravity model + servo + gripper + telemetry at 1 kHz.
// Each tick is timed alone; the counters give its median and 99th percentile (us). The
// baseline in the same run, BM_Baseline_ForwardKinematics, is one forward kinematics of the
// arm; `ratio_to_fk` is the median tick in units of that baseline, which is what to compare
// across machines.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "firmware/core/firmware.h"
#include "firmware/core/ik.h"
#include "firmware/core/virtual_fixture.h"
#include "tests/firmware/fixture_models.h"
#include "wire/frame.h"
#include "hal/fake/fake_hal.h"
#include "proto/schema_hash.h"
#include <pb_encode.h>

namespace apprentice::fw {
namespace {

double g_fk_ns = 0.0;

Vector6d home() {
  Vector6d q;
  q << 0, -1.571, 1.571, -1.571, -1.571, 0;
  return q;
}

void BM_Baseline_ForwardKinematics(benchmark::State& state) {
  const ArmModel m = ArmModel::ur5();
  Vector6d q = home();
  Kinematics k;
  for (auto _ : state) {
    forwardKinematics(m, q, k);
    benchmark::DoNotOptimize(k);
    q[0] += 1e-6;
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 100000; ++i) {
    forwardKinematics(m, q, k);
    benchmark::DoNotOptimize(k);
    q[0] += 1e-6;
  }
  g_fk_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / 1e5;
  state.counters["fk_ns"] = g_fk_ns;
}
BENCHMARK(BM_Baseline_ForwardKinematics);

void inject(hal::fake::FakeBoard& b, apprentice_link_Envelope e, uint32_t seq) {
  e.seq = seq;
  uint8_t payload[wire::kMaxEnvelopeSize], frame[wire::kMaxFrameSize];
  pb_ostream_t os = pb_ostream_from_buffer(payload, sizeof(payload));
  pb_encode(&os, apprentice_link_Envelope_fields, &e);
  b.link.inject(frame, wire::encodeFrame(payload, os.bytes_written, frame, sizeof(frame)));
}

void BM_ControlCycle_CartesianMove(benchmark::State& state) {
  hal::fake::FakeBoard board;
  for (int i = 0; i < 6; ++i) board.arm.state.position_rad[i] = home()[i];
  for (int i = 0; i < 6; ++i) board.arm.lim[i] = {-6.28, 6.28, 3.15, i < 3 ? 150.0 : 28.0};
  Firmware fw(board.hal(), defaultFirmwareConfig());
  fw.init();
  uint32_t seq = 0;
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_hello_tag;
  e.body.hello.protocol_version = proto::kProtocolVersion;
  e.body.hello.schema_hash = proto::kSchemaHash;
  inject(board, e, ++seq);
  fw.tick();
  std::vector<double> ns;
  ns.reserve(1 << 20);
  uint8_t sink[8192];
  bool up = true;
  for (auto _ : state) {
    if (fw.motion() == apprentice_link_MotionState_MOTION_IDLE) {
      // Keep a Cartesian move running: 10 cm up and down.
      Eigen::Isometry3d goal = fw.toolPose();
      goal.translation().z() += up ? 0.1 : -0.1;
      up = !up;
      const Eigen::Quaterniond q(goal.linear());
      e = apprentice_link_Envelope_init_zero;
      e.which_body = apprentice_link_Envelope_cartesian_move_tag;
      e.body.cartesian_move.has_target = true;
      e.body.cartesian_move.target = {float(goal.translation().x()), float(goal.translation().y()),
                                      float(goal.translation().z()), float(q.w()), float(q.x()),
                                      float(q.y()), float(q.z())};
      inject(board, e, ++seq);
    }
    const auto t0 = std::chrono::steady_clock::now();
    fw.tick();
    ns.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    board.advance(1000);
    while (board.link.drain(sink, sizeof(sink)) > 0) {
    }
    if (board.clock.now_us % 50000 == 0) {  // heartbeat every 50 ms of firmware time
      e = apprentice_link_Envelope_init_zero;
      e.which_body = apprentice_link_Envelope_heartbeat_tag;
      inject(board, e, ++seq);
    }
  }
  std::sort(ns.begin(), ns.end());
  const double median = ns[ns.size() / 2] * 1e-3, p99 = ns[ns.size() * 99 / 100] * 1e-3;
  state.counters["median_us"] = median;
  state.counters["p99_us"] = p99;
  if (g_fk_ns > 0) state.counters["ratio_to_fk"] = median * 1e3 / g_fk_ns;
  state.counters["faults"] = fw.faults();
}
BENCHMARK(BM_ControlCycle_CartesianMove)->MinTime(2.0);

// The firmware's fixture step: 8 line states with 256 support vectors each, 3-D inputs:
// eqs. 2.4-2.7 for one new observation plus eqs. 2.1-2.2 on the operator's velocity. Arg 0:
// a dead-zone step (observe); arg 1: the estimate at a glove sample in between (preview,
// the weighted step).
void BM_FixtureStep_8States256Sv(benchmark::State& state) {
  static apprentice_fixture_FixtureModel m;
  testing::fillLargestModel(m);
  static VirtualFixture vf;
  if (vf.set(m, proto::kFixtureSchemaHash) != hal::Status::kOk) {
    state.SkipWithError("model rejected");
    return;
  }
  std::vector<double> ns;
  ns.reserve(1 << 20);
  float x[3] = {0.6f, 0.8f, 0.0f}, v[3] = {0.1f, 0.05f, 0.0f}, out[3];
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    if (state.range(0) == 0)
      vf.observe(x);  // a dead-zone step
    else
      vf.preview(x, 0.5f);  // a glove sample in between: the step so far
    vf.apply(v, out);
    ns.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(out);
    x[2] += 1e-7f;
  }
  std::sort(ns.begin(), ns.end());
  state.counters["median_us"] = ns[ns.size() / 2] * 1e-3;
  state.counters["p99_us"] = ns[ns.size() * 99 / 100] * 1e-3;
  if (g_fk_ns > 0) state.counters["ratio_to_fk"] = ns[ns.size() / 2] / g_fk_ns;
}
BENCHMARK(BM_FixtureStep_8States256Sv)->Arg(0)->Arg(1);

void BM_Ik_ColdStart(benchmark::State& state) {
  const ArmModel m = ArmModel::ur5();
  Kinematics k;
  Vector6d q_true = home();
  q_true[0] += 0.3;
  q_true[1] += 0.2;
  forwardKinematics(m, q_true, k);
  for (auto _ : state) {
    Vector6d q = home();
    benchmark::DoNotOptimize(solveIk(m, k.tool, Vector6d::Constant(-6.28), Vector6d::Constant(6.28), q));
  }
}
BENCHMARK(BM_Ik_ColdStart);

}  // namespace
}  // namespace apprentice::fw

BENCHMARK_MAIN();
