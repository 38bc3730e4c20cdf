// Counts heap allocations made inside Firmware::tick() across 10,000 control cycles with
// link traffic, moves, gripper commands, status and parameter requests. Any malloc, calloc,
// realloc or operator new in that window fails the test.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include "firmware/core/grasp_map_net.h"
#include "firmware/core/virtual_fixture.h"
#include "tests/firmware/fixture_models.h"
#include "tests/firmware/fw_harness.h"

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace

extern "C" void* malloc(size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }
void* operator new(size_t n) {
  if (g_counting) ++g_allocations;
  void* p = __libc_malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete(void* p, size_t) noexcept { __libc_free(p); }

namespace apprentice::fw {
namespace {

TEST(FirmwareAllocation, CountingWorks) {
  g_counting = true;
  void* p = malloc(16);
  g_counting = false;
  free(p);
  EXPECT_EQ(g_allocations, 1);
  g_allocations = 0;
}

TEST(FirmwareAllocation, NoHeapUseIn10000ControlCycles) {
  testing::Harness h;
  h.init();
  h.hello();
  apprentice_link_Envelope cfg = apprentice_link_Envelope_init_zero;
  cfg.which_body = apprentice_link_Envelope_telemetry_config_tag;
  cfg.body.telemetry_config.telemetry_hz = 1000;
  cfg.body.telemetry_config.glove = true;
  h.send(cfg);
  Vector6d target;
  target << 0.5, -1.3, 1.4, -1.571, -1.571, 0.3;
  g_allocations = 0;
  for (int i = 0; i < 10000; ++i) {
    // Host side (may allocate): commands at chosen ticks.
    if (i == 10) h.jointMove(target);
    if (i % 50 == 0) h.simple(apprentice_link_Envelope_heartbeat_tag);
    if (i == 3000) {
      Eigen::Isometry3d goal = h.fw->toolPose();
      goal.translation().z() -= 0.05;
      h.cartesianMove(goal);
    }
    if (i == 6000) {
      apprentice_link_Envelope g = apprentice_link_Envelope_init_zero;
      g.which_body = apprentice_link_Envelope_gripper_tag;
      g.body.gripper.mode = apprentice_link_GripperCommand_Mode_MODE_CLOSE;
      h.send(g);
    }
    if (i % 997 == 0) h.simple(apprentice_link_Envelope_status_request_tag);
    if (i % 333 == 0) {
      hal::GloveReading r{};
      r.time_us = h.board.clock.now_us;
      for (auto& s : r.sensor) s.quaternion[0] = 1.0;
      h.board.glove.push(r);
    }
    if (i == 7000) h.injectRaw({0x01, 0x02, 0x00, 0xff, 0xff, 0x00});
    // Firmware side: counted.
    g_counting = true;
    h.fw->tick();
    g_counting = false;
    h.board.advance(1000);
    h.drain();
  }
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(h.fw->ticks(), 10001u);
  EXPECT_GE(h.count(apprentice_link_Envelope_telemetry_tag), 9900u);  // 1 kHz stream ran
  EXPECT_GE(h.count(apprentice_link_Envelope_glove_tag), 30u);
  EXPECT_GE(h.count(apprentice_link_Envelope_status_tag), 10u);
}

}  // namespace
}  // namespace apprentice::fw

namespace apprentice::fw {
namespace {

TEST(FirmwareAllocation, FixtureStepDoesNotAllocate) {
  const auto m = testing::lineStatesModel({{{1, 0, 0}}, {{0, 1, 0}}});
  static VirtualFixture vf;
  ASSERT_EQ(vf.set(*m, proto::kFixtureSchemaHash), hal::Status::kOk);
  float x[3] = {1, 0, 0}, v[3] = {0.1f, 0.02f, 0}, out[3];
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 10000; ++i) {
    x[1] = (i % 100) * 0.01f;
    if (i % 3 == 0)
      vf.observe(x);
    else
      vf.preview(x, 0.3f * static_cast<float>(i % 3));
    vf.apply(v, out);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_GT(out[0], 0.0f);
}

}  // namespace
}  // namespace apprentice::fw

namespace apprentice::fw {
namespace {

// The grasp mapping network's forward pass (thesis 4.1.2) at every glove sample: a network of
// the largest size the firmware holds, loaded and run 10,000 times on inputs and 10,000 times on
// glove samples without touching the heap.
TEST(FirmwareAllocation, GraspMapForwardPassDoesNotAllocate) {
  static GraspMapNetParams p;
  p.inputs = GraspMapNetParams::kMaxInputs;
  p.hidden = GraspMapNetParams::kMaxHidden;
  p.joints = GraspMapNetParams::kMaxJoints;
  for (int i = 0; i < p.inputs; ++i) {
    p.input_min[i] = -0.1f;
    p.input_max[i] = 0.1f;
  }
  for (int j = 0; j < p.joints; ++j) {
    p.joint_min_rad[j] = 0.0f;
    p.joint_max_rad[j] = 1.5f;
  }
  for (int k = 0; k < (p.inputs + 1) * p.hidden; ++k) p.hidden_weights[k] = 0.01f * static_cast<float>(k % 17 - 8);
  for (int k = 0; k < (p.hidden + 1) * p.joints; ++k) p.output_weights[k] = 0.02f * static_cast<float>(k % 13 - 6);
  p.alpha = 2.0f / 3.0f;
  p.beta = 1.7159f;
  static GraspMapNet net;
  float x[GraspMapNetParams::kMaxInputs], q[GraspMapNetParams::kMaxJoints] = {};
  hal::GloveReading glove{};
  for (auto& s : glove.sensor) s.quaternion[0] = 1.0;
  float sum = 0;
  g_allocations = 0;
  g_counting = true;
  const hal::Status loaded = net.load(p);
  for (int i = 0; i < 10000; ++i) {
    for (int k = 0; k < p.inputs; ++k) x[k] = 0.0001f * static_cast<float>((i * 7 + k * 13) % 2000 - 1000);
    net.forward(x, q);
    sum += q[i % p.joints];
    glove.sensor[1 + i % 3].position_m[i % 3] = 0.00001 * (i % 100);
    net.mapGlove(glove, 0.05f, q);  // eq. 4.1 from a glove sample, then the network
    sum += q[0];
  }
  g_counting = false;
  EXPECT_EQ(loaded, hal::Status::kOk);
  EXPECT_EQ(g_allocations, 0);
  EXPECT_GT(sum, 0.0f);  // the network ran
}

}  // namespace
}  // namespace apprentice::fw
