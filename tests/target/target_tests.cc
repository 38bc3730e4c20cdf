// The firmware's control-cycle and virtual-fixture-step tests on the emulated Cortex-M7
// (qemu-system-arm -M mps2-an500 -icount shift=0 -semihosting): a subset of
// tests/firmware/firmware_test.cc and virtual_fixture_test.cc with the same assertions, run
// by a small freestanding runner (no GoogleTest on the target), and the instruction counts
// of a control cycle and of a fixture step. Prints one line per test and "N passed,
// M failed"; the exit code is the number of failed tests.
#include <math.h>
#include <stdint.h>
#include <string.h>

#include <algorithm>
#include <new>

#include "firmware/core/virtual_fixture.h"
#include "tests/firmware/fixture_model_builders.h"
#include "tests/target/semihost.h"
#include "tests/target/target_harness.h"
#include "wire/crc32.h"

namespace apprentice::target_test {

// ---- the runner -----------------------------------------------------------------------

namespace {

int g_failed_checks = 0;

void fail(const char* file, int line, const char* what) {
  ++g_failed_checks;
  write("    ");
  write(file);
  write(":");
  writeInt(line);
  write(": failed: ");
  write(what);
  write("\n");
}

void failNear(const char* file, int line, const char* a, const char* b, double va, double vb, double tol) {
  fail(file, line, a);
  write("      ");
  writeFixed(va, 6);
  write(" is not within ");
  writeFixed(tol, 6);
  write(" of ");
  write(b);
  write(" = ");
  writeFixed(vb, 6);
  write("\n");
}

}  // namespace

#define CHECK(cond) \
  do {              \
    if (!(cond)) ::apprentice::target_test::fail(__FILE__, __LINE__, #cond); \
  } while (0)
/// As CHECK, and the test stops here when it fails.
#define REQUIRE(cond)                                                          \
  do {                                                                         \
    if (!(cond)) {                                                             \
      ::apprentice::target_test::fail(__FILE__, __LINE__, #cond);              \
      return;                                                                  \
    }                                                                          \
  } while (0)
#define CHECK_NEAR(a, b, tol)                                                              \
  do {                                                                                     \
    const double va_ = (a), vb_ = (b);                                                     \
    if (!(fabs(va_ - vb_) <= (tol)))                                                       \
      ::apprentice::target_test::failNear(__FILE__, __LINE__, #a, #b, va_, vb_, (tol));    \
  } while (0)

// ---- storage ----------------------------------------------------------------------------

namespace {

// The fakes and the tests' models are outside the firmware's budget (external memory); the
// Firmware itself is in .bss (fw::constructBoardFirmware).
__attribute__((section(".extmem"))) alignas(TestBoard) unsigned char g_board_storage[sizeof(TestBoard)];
__attribute__((section(".extmem"))) alignas(Harness) unsigned char g_harness_storage[sizeof(Harness)];
__attribute__((section(".extmem"))) alignas(fw::VirtualFixture) unsigned char g_vf_storage[3][sizeof(fw::VirtualFixture)];
__attribute__((section(".extmem"))) apprentice_fixture_FixtureModel g_model;
__attribute__((section(".extmem"))) uint8_t g_image[apprentice_fixture_FixtureModel_size];
__attribute__((section(".extmem"))) CycleSamples g_samples;

/// A fresh VirtualFixture in slot i.
fw::VirtualFixture& freshFixture(int i) { return *new (g_vf_storage[i]) fw::VirtualFixture(); }

size_t encodeModel(const apprentice_fixture_FixtureModel& m) {
  pb_ostream_t os = pb_ostream_from_buffer(g_image, sizeof(g_image));
  return pb_encode(&os, apprentice_fixture_FixtureModel_fields, &m) ? os.bytes_written : 0;
}

Vector6d home() {
  Vector6d q;
  q << 0, -1.571, 1.571, -1.571, -1.571, 0;
  return q;
}

constexpr uint32_t kInstructionsPerCycle = 1000000000u / mps2::kCpuHz;  // 1 ns each, 25 MHz

/// Median and largest of the samples, in instructions.
void printCounts(const char* what, CycleSamples& s) {
  if (s.n == 0) return;
  std::sort(s.ticks, s.ticks + s.n);
  write("  instructions per ");
  write(what);
  write(": median ");
  writeInt(static_cast<int64_t>(s.ticks[s.n / 2]) * kInstructionsPerCycle);
  write(", max ");
  writeInt(static_cast<int64_t>(s.ticks[s.n - 1]) * kInstructionsPerCycle);
  write(" (");
  writeInt(s.n);
  write(" samples)\n");
}

}  // namespace

Harness& freshHarness() {
  auto* board = new (g_board_storage) TestBoard();
  const Vector6d q = home();
  for (int i = 0; i < 6; ++i) board->arm.state.position_rad[i] = q[i];
  for (int i = 0; i < 6; ++i) board->arm.lim[i] = {-6.28, 6.28, 3.15, i < 3 ? 150.0 : 28.0};
  board->arm.lim[2] = {-3.14, 3.14, 3.15, 150.0};
  for (int i = 0; i < 6; ++i) board->arm.inertia_kg_m2[i] = i < 3 ? 2.0 : 0.05;
  fw::Firmware& f = fw::constructBoardFirmware(board->hal(), fw::defaultFirmwareConfig());
  return *new (g_harness_storage) Harness(*board, f);
}

// ---- the counter ----------------------------------------------------------------------

/// The clock counts instructions: 40,000 instructions of straight-line code, and a million
/// turns of a two-instruction loop, read as that many within a clock count.
void CounterCountsInstructions() {
  uint32_t t0 = mps2::cycles();
  __asm volatile(".rept 40000\n nop\n .endr" ::: "memory");
  const uint64_t straight = uint64_t{mps2::cycles() - t0} * kInstructionsPerCycle;
  t0 = mps2::cycles();
  uint32_t n = 1000000;
  __asm volatile("1: subs %0, %0, #1\n bne 1b" : "+r"(n));
  const uint64_t loop = uint64_t{mps2::cycles() - t0} * kInstructionsPerCycle;
  write("  40,000 instructions in a row counted as ");
  writeInt(static_cast<int64_t>(straight));
  write("; 1,000,000 turns of a two-instruction loop as ");
  writeInt(static_cast<int64_t>(loop));
  write("\n");
  CHECK_NEAR(static_cast<double>(straight), 40000.0, 2.0 * kInstructionsPerCycle + 60);
  CHECK_NEAR(static_cast<double>(loop), 2e6, 2.0 * kInstructionsPerCycle + 60);
}

// ---- the control cycle (tests/firmware/firmware_test.cc) -------------------------------

void HoldsStillAgainstGravityWithoutCommands() {
  Harness& h = freshHarness();
  REQUIRE(h.init() == hal::Status::kOk);
  g_samples.n = 0;
  h.samples = &g_samples;
  h.run(2000);
  h.samples = nullptr;
  CHECK((h.jointPositions() - home()).cwiseAbs().maxCoeff() < 1e-3);
  printCounts("control cycle holding the arm", g_samples);
}

void AnswersHelloAndRefusesMismatchedSchema() {
  Harness& h = freshHarness();
  REQUIRE(h.init() == hal::Status::kOk);
  h.hello(proto::kProtocolVersion, proto::kSchemaHash ^ 0xdeadbeef);
  REQUIRE(h.hellos == 1);
  CHECK(!h.last_hello.accepted);
  CHECK(strstr(h.last_hello.reason, "schema hash") != nullptr);
  CHECK(h.last_hello.schema_hash == proto::kSchemaHash);
  CHECK(!h.fw.handshaken());
  const uint32_t seq = h.jointMove(home());
  h.tick();
  CHECK(h.resultFor(seq) == apprentice_link_Result_RESULT_NOT_HANDSHAKEN);
  CHECK(h.fw.linkCounters().not_handshaken == 1u);
  h.hello(proto::kProtocolVersion + 1, proto::kSchemaHash);
  CHECK(strstr(h.last_hello.reason, "protocol version") != nullptr);
  h.hello();
  CHECK(h.last_hello.accepted);
  CHECK(h.fw.handshaken());
  CHECK(strcmp(h.last_hello.board, "fake") == 0);
}

void JointMoveReachesTargetAndReportsCompletion() {
  Harness& h = freshHarness();
  REQUIRE(h.start());
  Vector6d target = home();
  target[0] += 0.8;
  target[1] += 0.3;
  target[4] -= 0.5;
  const uint32_t seq = h.jointMove(target);
  h.tick();
  REQUIRE(h.resultFor(seq) == apprentice_link_Result_RESULT_OK);
  CHECK(h.fw.motion() == apprentice_link_MotionState_MOTION_JOINT_MOVE);
  REQUIRE(h.runUntilIdle(10000));
  h.run(500);
  CHECK((h.jointPositions() - target).cwiseAbs().maxCoeff() < 2e-3);
  REQUIRE(h.telemetries > 0);
  CHECK(h.last_telemetry.motion_seq == seq);
  CHECK(h.last_telemetry.motion_result == apprentice_link_Result_RESULT_OK);
  CHECK(h.last_telemetry.motion == apprentice_link_MotionState_MOTION_IDLE);
  CHECK(h.fw.faults() == 0u);
}

void CartesianMoveFollowsAStraightLine() {
  Harness& h = freshHarness();
  REQUIRE(h.start());
  const Eigen::Isometry3d start = h.fw.toolPose();
  Eigen::Isometry3d goal = start;
  goal.translation() += Eigen::Vector3d(0.10, 0.15, -0.12);
  const uint32_t seq = h.cartesianMove(goal, 0.2f);
  h.tick();
  REQUIRE(h.resultFor(seq) == apprentice_link_Result_RESULT_OK);
  const Eigen::Vector3d dir = (goal.translation() - start.translation()).normalized();
  double worst = 0.0;
  g_samples.n = 0;
  h.samples = &g_samples;  // the control cycle of the benchmark: link, DLS IK, gravity, servo
  int i = 0;
  for (; i < 10000 && !h.idle(); ++i) {
    if (h.fw.ticks() % 50 == 0) h.simple(apprentice_link_Envelope_heartbeat_tag);
    h.tick();
    const Eigen::Vector3d d = h.fw.toolPose().translation() - start.translation();
    worst = std::max(worst, (d - dir * d.dot(dir)).norm());
  }
  h.samples = nullptr;
  REQUIRE(h.idle());
  h.run(300);
  CHECK((h.fw.toolPose().translation() - goal.translation()).norm() < 2e-3);
  CHECK(worst < 3e-3);  // the measured tool path stays within 3 mm of the line
  printCounts("control cycle in a Cartesian move", g_samples);
}

void RejectsTargetsOutsideLimitsAndWorkspace() {
  Harness& h = freshHarness();
  REQUIRE(h.start());
  Vector6d bad = home();
  bad[2] = 3.5;  // the elbow's limit is pi
  const uint32_t s1 = h.jointMove(bad);
  Eigen::Isometry3d below = h.fw.toolPose();
  below.translation().z() = -0.2;  // under the table
  const uint32_t s2 = h.cartesianMove(below);
  Eigen::Isometry3d far = h.fw.toolPose();
  far.translation() << -0.9, 0.6, 0.2;  // inside the box but out of reach
  const uint32_t s3 = h.cartesianMove(far);
  Vector6d nan = home();
  nan[0] = NAN;
  const uint32_t s4 = h.jointMove(nan);
  h.tick();
  CHECK(h.resultFor(s1) == apprentice_link_Result_RESULT_INVALID);
  CHECK(h.resultFor(s2) == apprentice_link_Result_RESULT_UNREACHABLE);
  CHECK(h.resultFor(s3) == apprentice_link_Result_RESULT_UNREACHABLE);
  CHECK(h.resultFor(s4) == apprentice_link_Result_RESULT_INVALID);
  CHECK(h.idle());
}

void WatchdogStopsAMoveWhenTheLinkGoesSilent() {
  Harness& h = freshHarness();
  REQUIRE(h.start());
  Vector6d target = home();
  target[0] += 2.5;  // a long move: about 3 s at half speed
  const uint32_t seq = h.jointMove(target);
  h.tick();
  REQUIRE(h.resultFor(seq) == apprentice_link_Result_RESULT_OK);
  // Silence from now on: the watchdog trips 250 ms after the last frame.
  int ticks_to_trip = 0;
  while (!(h.fw.faults() & (1u << apprentice_link_FaultCode_FAULT_WATCHDOG)) && ticks_to_trip < 2000) {
    h.tick();
    ++ticks_to_trip;
  }
  CHECK(ticks_to_trip >= 249);
  CHECK(ticks_to_trip <= 252);
  REQUIRE(h.faults_received > 0);
  CHECK(h.last_fault.code == apprentice_link_FaultCode_FAULT_WATCHDOG);
  const double q_at_trip = h.jointPositions()[0];
  for (int i = 0; i < 3000 && h.fw.motion() == apprentice_link_MotionState_MOTION_STOPPING; ++i) h.tick();
  REQUIRE(h.fw.motion() != apprentice_link_MotionState_MOTION_STOPPING);
  h.run(500);
  // A controlled stop, at rest well before the target within the braking distance.
  CHECK(h.jointPositions()[0] < target[0] - 0.5);
  CHECK(h.jointPositions()[0] - q_at_trip < 0.9);
  CHECK(fabs(h.board.arm.state.velocity_rad_s[0]) < 1e-2);
  CHECK(h.fw.motion() == apprentice_link_MotionState_MOTION_FAULT);
  const uint32_t s2 = h.jointMove(home());
  h.tick();
  CHECK(h.resultFor(s2) == apprentice_link_Result_RESULT_REJECTED);
  const uint32_t s3 = h.simple(apprentice_link_Envelope_reset_tag);
  h.tick();
  CHECK(h.resultFor(s3) == apprentice_link_Result_RESULT_OK);
  CHECK(h.fw.faults() == 0u);
}

void EStopHoldsAndLatches() {
  Harness& h = freshHarness();
  REQUIRE(h.start());
  Vector6d target = home();
  target[0] += 1.0;
  h.jointMove(target);
  h.run(300);
  const uint32_t s = h.simple(apprentice_link_Envelope_estop_tag);
  h.tick();
  CHECK(h.resultFor(s) == apprentice_link_Result_RESULT_OK);
  CHECK(h.fw.motion() == apprentice_link_MotionState_MOTION_ESTOP);
  const double q0 = h.jointPositions()[0];
  h.run(1000);
  CHECK(fabs(h.jointPositions()[0] - q0) < 0.15);  // caught while moving, then held
  const double q1 = h.jointPositions()[0];
  h.run(1000);
  CHECK(fabs(h.jointPositions()[0] - q1) < 1e-3);
  const uint32_t s2 = h.jointMove(home());
  h.tick();
  CHECK(h.resultFor(s2) == apprentice_link_Result_RESULT_REJECTED);
}

void TorqueIsClampedAndPersistentSaturationIsAFault() {
  Harness& h = freshHarness();
  REQUIRE(h.start());
  h.emulate_gravity = false;
  for (int i = 0; i < 6; ++i) h.board.arm.disturbance_nm[i] = 0.0;
  h.board.arm.disturbance_nm[3] = 200.0;  // far beyond what joint 4's 28 N m can hold
  h.run(400);
  for (int i = 0; i < 6; ++i) CHECK(fabs(h.fw.commandedTorque()[i]) <= h.board.arm.lim[i].torque_max_nm + 1e-9);
  CHECK(h.fw.faults() & (1u << apprentice_link_FaultCode_FAULT_TORQUE_LIMIT));
}

const float kThreeLines[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

void ModelUploadIsCheckedBeforeItIsStored() {
  Harness& h = freshHarness();
  REQUIRE(h.start());
  fw::testing::fillLineStatesModel(g_model, kThreeLines, 3);
  const size_t n = encodeModel(g_model);
  REQUIRE(n > 0);
  const uint32_t crc = wire::crc32(g_image, n);
  CHECK(h.upload(g_image, n, crc) == apprentice_link_Result_RESULT_OK);
  CHECK(h.fw.modelGeneration() == 1u);
  CHECK(h.fw.fixture().states() == 3);
  // One bit flipped in transit: refused by the CRC, the stored model stays.
  g_image[n / 2] ^= 0x40;
  CHECK(h.upload(g_image, n, crc) == apprentice_link_Result_RESULT_INVALID);
  CHECK(h.fw.modelGeneration() == 1u);
  CHECK(h.fw.fixture().states() == 3);
}

/// One glove sample now, the back-of-hand sensor at p (identity orientation).
void pushHand(Harness& h, double x, double y, double z) {
  hal::GloveReading r{};
  r.time_us = h.board.clock.now_us;
  r.sensor[0].position_m[0] = x;
  r.sensor[0].position_m[1] = y;
  r.sensor[0].position_m[2] = z;
  r.sensor[0].quaternion[0] = 1.0;
  h.board.glove.push(r);
}

/// Teleoperation: the hand moves +x at 0.1 m/s with +-4 mm of sideways tremor at 1 Hz; the
/// standard deviation of the tool's y after the first second, and how far it went in x.
bool teleopSideways(bool use_fixture, double& sideways_m, double& forward_m) {
  Harness& h = freshHarness();
  if (!h.start()) return false;
  if (use_fixture) {
    fw::testing::fillLineStatesModel(g_model, kThreeLines, 3);
    const size_t n = encodeModel(g_model);
    if (h.upload(g_image, n, wire::crc32(g_image, n)) != apprentice_link_Result_RESULT_OK) return false;
  }
  apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
  e.which_body = apprentice_link_Envelope_teleop_tag;
  e.body.teleop.enable = true;
  e.body.teleop.use_fixture = use_fixture;
  const uint32_t seq = h.send(e);
  h.tick();
  if (h.resultFor(seq) != apprentice_link_Result_RESULT_OK) return false;
  CHECK(h.fw.motion() == apprentice_link_MotionState_MOTION_TELEOP);
  const Eigen::Vector3d start = h.fw.toolPose().translation();
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  if (use_fixture) {
    g_samples.n = 0;
    h.samples = &g_samples;
  }
  for (int i = 0; i < 3000; ++i) {
    if (i % 33 == 0) {
      const double t = i * 1e-3;
      pushHand(h, 0.1 * t, 0.004 * sin(2 * 3.14159265358979 * t), 0.0);
    }
    if (i % 50 == 0) h.simple(apprentice_link_Envelope_heartbeat_tag);
    h.tick();
    const double dy = h.fw.toolPose().translation().y() - start.y();
    if (i >= 1000) {
      sum += dy;
      sum2 += dy * dy;
      ++n;
    }
  }
  h.samples = nullptr;
  forward_m = h.fw.toolPose().translation().x() - start.x();
  CHECK(h.fw.faults() == 0u);
  if (use_fixture) {
    CHECK(h.fw.fixture().state() == 0);
    CHECK(h.fw.fixture().fixturingFactor() > 0.6f);
    printCounts("control cycle in teleoperation with the fixture", g_samples);
  }
  const double mean = sum / n;
  sideways_m = sqrt(sum2 / n - mean * mean);
  return true;
}

void TeleoperationFollowsTheHandAndTheFixtureHoldsTheLine() {
  double free_y = 0, fixed_y = 0, fwd_free = 0, fwd_fixed = 0;
  REQUIRE(teleopSideways(false, free_y, fwd_free));
  REQUIRE(teleopSideways(true, fixed_y, fwd_fixed));
  CHECK_NEAR(fwd_free, 0.3, 0.03);   // the tool moved with the hand
  CHECK_NEAR(fwd_fixed, 0.3, 0.05);  // the fixture keeps the speed (eq. 2.2)
  CHECK(free_y > 0.0025);            // the tremor goes through without a fixture
  CHECK(fixed_y < 0.75 * free_y);    // and is damped with one
}

// ---- the fixture step (tests/firmware/virtual_fixture_test.cc) --------------------------

constexpr uint32_t kHash = proto::kFixtureSchemaHash;

void FixtureOnVelocityEq21And22() {
  fw::VirtualFixture& vf = freshFixture(0);
  fw::testing::fillTwoStateModel(g_model);
  g_model.xi = 1.0f;
  REQUIRE(vf.set(g_model, kHash) == hal::Status::kOk);
  const float v[3] = {0.3f, 0.4f, 0.0f}, x[3] = {1, 0, 0};
  float out[3];
  vf.apply(v, out);  // before any observation: no fixture
  CHECK(out[0] == 0.3f);
  CHECK(out[1] == 0.4f);
  for (int i = 0; i < 30; ++i) vf.observe(x);
  REQUIRE(vf.state() == 0);
  const float k = vf.fixturingFactor();
  const float hx = 0.3f * k, hy = 0.4f * (1 - k), n = sqrtf(hx * hx + hy * hy);
  vf.apply(v, out);
  CHECK_NEAR(out[0], hx / n * 0.5f, 1e-5);
  CHECK_NEAR(out[1], hy / n * 0.5f, 1e-5);
  CHECK_NEAR(sqrtf(out[0] * out[0] + out[1] * out[1]), 0.5f, 1e-5);  // the speed is kept
}

void DecisionValueEq24() {
  fw::VirtualFixture& vf = freshFixture(0);
  fw::testing::fillTwoStateModel(g_model);
  REQUIRE(vf.set(g_model, kHash) == hal::Status::kOk);
  const float x[3] = {0.6f, 0.8f, 0.0f};
  // gamma = 1 / (2 * 2^2) = 0.125; |x - ex|^2 = 0.8; |x - ey|^2 = 0.4
  CHECK_NEAR(vf.decision(0, x), 4 * exp(-0.125 * 0.8) - 4 * exp(-0.125 * 0.4) + 0.1, 1e-5);
  CHECK_NEAR(vf.decision(1, x), -4 * exp(-0.125 * 0.8) + 4 * exp(-0.125 * 0.4) + 0.1, 1e-5);
}

void StateProbabilityEq25() {
  fw::VirtualFixture& vf = freshFixture(0);
  fw::testing::fillTwoStateModel(g_model);
  REQUIRE(vf.set(g_model, kHash) == hal::Status::kOk);
  const float x[3] = {0.6f, 0.8f, 0.0f};
  const double g0 = 1 / (1 + exp(-0.5 * vf.decision(0, x)));
  const double g1 = 1 / (1 + exp(-0.5 * vf.decision(1, x)));
  float p[fw::VirtualFixture::kMaxStates];
  vf.stateGivenObservation(x, p);
  CHECK_NEAR(p[0], g0 * (1 - g1), 1e-6);
  CHECK_NEAR(p[1], g1 * (1 - g0), 1e-6);
}

void StateUpdateEq27AndFixturingFactor() {
  fw::VirtualFixture& vf = freshFixture(0);
  fw::testing::fillTwoStateModel(g_model);
  REQUIRE(vf.set(g_model, kHash) == hal::Status::kOk);
  const float x[3] = {0.6f, 0.8f, 0.0f}, y[3] = {1, 0, 0};
  float b1[8], b2[8];
  vf.stateGivenObservation(x, b1);
  vf.stateGivenObservation(y, b2);
  vf.observe(x);  // the first observation: p_i ~ pi_i b_i(x)
  double h0 = 0.5 * b1[0], h1 = 0.5 * b1[1];
  const double p0 = h0 / (h0 + h1), p1 = h1 / (h0 + h1);
  CHECK_NEAR(vf.probabilities()[0], p0, 1e-6);
  CHECK_NEAR(vf.probabilities()[1], p1, 1e-6);
  CHECK(vf.state() == (p1 > p0 ? 1 : 0));
  vf.observe(y);  // the second: p_i ~ b_i(y) sum_j p_j A[j][i]
  h0 = b2[0] * (p0 * 0.7 + p1 * 0.3);
  h1 = b2[1] * (p0 * 0.3 + p1 * 0.7);
  const double q0 = h0 / (h0 + h1);
  CHECK_NEAR(vf.probabilities()[0], q0, 1e-6);
  CHECK(vf.state() == 0);
  CHECK_NEAR(vf.fixturingFactor(), std::max(0.5, q0 * 0.8), 1e-6);
  vf.restart();  // unsure: k never drops below 0.5
  const float mid[3] = {0.7071f, 0.7071f, 0.0f};
  vf.observe(mid);
  CHECK(vf.fixturingFactor() == 0.5f);
}

void WeightedStateUpdateIsAFractionOfEq27() {
  fw::VirtualFixture& vf = freshFixture(0);
  fw::testing::fillTwoStateModel(g_model);
  REQUIRE(vf.set(g_model, kHash) == hal::Status::kOk);
  const float x[3] = {0.6f, 0.8f, 0.0f}, y[3] = {1, 0, 0};
  float bx[8], by[8];
  vf.stateGivenObservation(x, bx);
  vf.stateGivenObservation(y, by);
  vf.observe(x, 0.25f);  // p_i ~ pi_i b_i(x)^w
  double h0 = 0.5 * pow(bx[0], 0.25), h1 = 0.5 * pow(bx[1], 0.25);
  const double p0 = h0 / (h0 + h1), p1 = 1 - p0;
  CHECK_NEAR(vf.probabilities()[0], p0, 1e-6);
  vf.observe(y, 0.5f);  // p_hat_i = b_i(y)^w ((1 - w) p_i + w sum_j p_j A[j][i])
  h0 = sqrt(by[0]) * (0.5 * p0 + 0.5 * (p0 * 0.7 + p1 * 0.3));
  h1 = sqrt(by[1]) * (0.5 * p1 + 0.5 * (p0 * 0.3 + p1 * 0.7));
  CHECK_NEAR(vf.probabilities()[0], h0 / (h0 + h1), 1e-6);
  CHECK_NEAR(vf.fixturingFactor(), std::max(0.5, std::max(h0, h1) / (h0 + h1) * 0.8), 1e-6);
  // Weight 1, and anything outside (0, 1), is the plain eq. 2.7 step.
  fw::VirtualFixture& a = freshFixture(1);
  fw::VirtualFixture& b = freshFixture(2);
  REQUIRE(a.set(g_model, kHash) == hal::Status::kOk);
  REQUIRE(b.set(g_model, kHash) == hal::Status::kOk);
  for (const float w : {1.0f, 0.0f, 2.0f, -1.0f}) {
    a.observe(x);
    b.observe(x, w);
    CHECK(a.probabilities()[0] == b.probabilities()[0]);
  }
}

void PreviewEstimatesWithoutKeeping() {
  fw::VirtualFixture& vf = freshFixture(0);
  fw::VirtualFixture& plain = freshFixture(1);
  fw::testing::fillTwoStateModel(g_model);
  g_model.xi = 1.0f;
  REQUIRE(vf.set(g_model, kHash) == hal::Status::kOk);
  REQUIRE(plain.set(g_model, kHash) == hal::Status::kOk);
  const float x[3] = {1, 0, 0}, y[3] = {0, 1, 0};
  float by[8];
  vf.stateGivenObservation(y, by);
  vf.preview(x, 0.9f);  // before any observation a preview starts from pi
  CHECK(vf.state() == 0);
  CHECK(vf.fixturingFactor() > 0.6f);
  const float v[3] = {0.1f, 0.1f, 0.0f};
  float out[3];
  vf.apply(v, out);
  CHECK(out[0] > out[1]);
  for (int i = 0; i < 5; ++i) {
    vf.observe(x);
    plain.observe(x);
  }
  const double p0 = plain.probabilities()[0], p1 = plain.probabilities()[1];
  vf.preview(y, 0.4f);  // part way into a +y step: the weighted update from the kept p
  const double h0 = pow(by[0], 0.4) * (0.6 * p0 + 0.4 * (p0 * 0.7 + p1 * 0.3));
  const double h1 = pow(by[1], 0.4) * (0.6 * p1 + 0.4 * (p0 * 0.3 + p1 * 0.7));
  CHECK_NEAR(vf.probabilities()[1], h1 / (h0 + h1), 1e-5);
  CHECK_NEAR(vf.fixturingFactor(), std::max(0.5, std::max(h0, h1) / (h0 + h1)), 1e-5);
  vf.preview(y, 0.9f);  // not kept: the next observation gives what it gives without it
  vf.observe(y);
  plain.observe(y);
  CHECK(vf.probabilities()[0] == plain.probabilities()[0]);
  CHECK(vf.state() == plain.state());
  CHECK(vf.fixturingFactor() == plain.fixturingFactor());
  vf.restart();  // restart() forgets previews too
  vf.apply(v, out);
  CHECK(out[0] == 0.1f);
  CHECK(out[1] == 0.1f);
}

/// The benchmark's fixture step (tests/firmware/control_cycle_bench.cc): the largest model,
/// 8 states x 256 support vectors; a dead-zone step (observe) and the estimate at a glove
/// sample in between (preview), each followed by the fixture on the velocity (apply).
void FixtureStepOnTheLargestModel() {
  fw::VirtualFixture& vf = freshFixture(0);
  fw::testing::fillLargestModel(g_model);
  REQUIRE(vf.set(g_model, kHash) == hal::Status::kOk);
  float x[3] = {0.6f, 0.8f, 0.0f}, out[3];
  const float v[3] = {0.1f, 0.05f, 0.0f};
  for (int mode = 0; mode < 2; ++mode) {
    g_samples.n = 0;
    for (int i = 0; i < 200; ++i) {
      const uint32_t t0 = mps2::cycles();
      if (mode == 0)
        vf.observe(x);
      else
        vf.preview(x, 0.5f);
      vf.apply(v, out);
      g_samples.add(mps2::cycles() - t0);
      x[2] += 1e-4f;
    }
    CHECK(vf.state() >= 0 && vf.state() < 8);
    CHECK(vf.fixturingFactor() >= 0.5f && vf.fixturingFactor() <= 1.0f);
    CHECK(out[0] == out[0] && out[1] == out[1]);
    printCounts(mode == 0 ? "fixture step (8 x 256, dead-zone step)" : "fixture step (8 x 256, between steps)",
                g_samples);
  }
}

struct TestCase {
  const char* name;
  void (*run)();
};

const TestCase kTests[] = {
    {"Counter.CountsInstructions", CounterCountsInstructions},
    {"Firmware.HoldsStillAgainstGravityWithoutCommands", HoldsStillAgainstGravityWithoutCommands},
    {"Firmware.AnswersHelloAndRefusesMismatchedSchema", AnswersHelloAndRefusesMismatchedSchema},
    {"Firmware.JointMoveReachesTargetAndReportsCompletion", JointMoveReachesTargetAndReportsCompletion},
    {"Firmware.CartesianMoveFollowsAStraightLine", CartesianMoveFollowsAStraightLine},
    {"Firmware.RejectsTargetsOutsideLimitsAndWorkspace", RejectsTargetsOutsideLimitsAndWorkspace},
    {"Firmware.WatchdogStopsAMoveWhenTheLinkGoesSilent", WatchdogStopsAMoveWhenTheLinkGoesSilent},
    {"Firmware.EStopHoldsAndLatches", EStopHoldsAndLatches},
    {"Firmware.TorqueIsClampedAndPersistentSaturationIsAFault", TorqueIsClampedAndPersistentSaturationIsAFault},
    {"Firmware.ModelUploadIsCheckedBeforeItIsStored", ModelUploadIsCheckedBeforeItIsStored},
    {"Firmware.TeleoperationFollowsTheHandAndTheFixtureHoldsTheLine",
     TeleoperationFollowsTheHandAndTheFixtureHoldsTheLine},
    {"VirtualFixture.FixtureOnVelocityEq21And22", FixtureOnVelocityEq21And22},
    {"VirtualFixture.DecisionValueEq24", DecisionValueEq24},
    {"VirtualFixture.StateProbabilityEq25", StateProbabilityEq25},
    {"VirtualFixture.StateUpdateEq27AndFixturingFactor", StateUpdateEq27AndFixturingFactor},
    {"VirtualFixture.WeightedStateUpdateIsAFractionOfEq27", WeightedStateUpdateIsAFractionOfEq27},
    {"VirtualFixture.PreviewEstimatesWithoutKeeping", PreviewEstimatesWithoutKeeping},
    {"VirtualFixture.FixtureStepOnTheLargestModel", FixtureStepOnTheLargestModel},
};

}  // namespace apprentice::target_test

namespace apprentice::mps2 {

// A fault in the test image: say so and stop the emulator with a failure.
void onFault() {
  uint32_t ipsr;  // the exception taken; 0: a call from thread mode (a pure virtual call)
  __asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  target_test::write("\nexception ");
  target_test::writeInt(ipsr);
  target_test::write(": the test image stopped\n");
  target_test::exit(100);
}

}  // namespace apprentice::mps2

int main() {
  using namespace apprentice::target_test;
  apprentice::mps2::startCycleCounter();
  write("firmware tests on the Cortex-M7 (");
  write(APPRENTICE_TARGET_BUILD);
  write(")\n");
  int passed = 0, failed = 0;
  for (const TestCase& t : kTests) {
    const int before = g_failed_checks;
    t.run();
    const bool ok = g_failed_checks == before;
    write(ok ? "[  OK  ] " : "[ FAIL ] ");
    write(t.name);
    write("\n");
    (ok ? passed : failed)++;
  }
  writeInt(passed);
  write(" passed, ");
  writeInt(failed);
  write(" failed\n");
  apprentice::target_test::exit(failed);
}
