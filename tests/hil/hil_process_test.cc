// HIL-style: apprentice-firmware runs as its own process on an ephemeral TCP port or a pty,
// and the host talks to it through the real link client. Every wait is on readiness lines,
// acknowledgements or firmware time carried in telemetry, never on sleeps.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <optional>
#include <random>

#include "wire/crc32.h"
#include "wire/frame.h"
#include "common/error.h"
#include "host/link/link_client.h"
#include "host/link/link_url.h"
#include "host/link/sim_client.h"
#include "host/link/transport.h"
#include "host/robot/demo.h"
#include "host/robot/model_upload.h"
#include "proto/schema_hash.h"
#include "host/robot/sim_process.h"

namespace apprentice::hil {
namespace {

using robot::SimProcess;
using robot::SimProcessOptions;

// Paced at 2x: fast, yet the host's 20 ms heartbeats stay far inside the 250 ms watchdog
// even on a busy machine.
SimProcessOptions options(const std::string& link = "tcp://127.0.0.1:0") {
  SimProcessOptions o;
  o.link_spec = link;
  o.speedup = 2.0;
  return o;
}

TEST(HilTcp, ReadinessLineHandshakeAndStatus) {
  SimProcess sim(options());
  EXPECT_EQ(sim.linkUrl().rfind("tcp://127.0.0.1:", 0), 0u) << sim.linkUrl();
  link::LinkClient c;
  const link::Hello h = c.open(sim.linkUrl());
  EXPECT_TRUE(h.accepted());
  EXPECT_EQ(h.board(), "sim-ur5");
  const link::Status s = c.status();
  EXPECT_TRUE(s.handshaken());
  EXPECT_EQ(s.faults(), 0u);
  EXPECT_EQ(s.motion(), link::MOTION_IDLE);
}

TEST(HilTcp, SchemaMismatchIsRefusedWithAClearMessage) {
  SimProcessOptions o = options();
  o.extra_args = {"--schema-hash", "12345678"};
  SimProcess sim(o);
  link::LinkClient c;
  try {
    c.open(sim.linkUrl());
    FAIL() << "a firmware built from another schema was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("schema"), std::string::npos) << m;
    EXPECT_NE(m.find("12345678"), std::string::npos) << m;
  }
}

TEST(HilTcp, JointAndCartesianMoves) {
  SimProcess sim(options());
  link::LinkClient c;
  c.open(sim.linkUrl());
  robot::Robot r(c);
  robot::Joints q = robot::homeJoints();
  q[0] += 0.4;
  r.moveJoints(q);
  link::Telemetry t = r.telemetry();
  EXPECT_NEAR(t.position_rad(0), q[0], 5e-3);
  Eigen::Isometry3d goal = r.toolPose();
  goal.translation().z() -= 0.1;
  r.moveTool(goal);
  // Settled within 2 mm of the goal, measured by the firmware's encoders.
  const link::Telemetry end = c.waitTelemetry(
      [&](const link::Telemetry& x) {
        return (robot::toIsometry(x.tool()).translation() - goal.translation()).norm() < 2e-3;
      }, 10.0, "tool at the goal", true);
  EXPECT_EQ(end.faults(), 0u);
}

TEST(HilTcp, PickAndPlaceAgainstGroundTruth) {
  SimProcess sim(options());
  link::LinkClient c;
  c.open(sim.linkUrl());
  link::SimClient s(sim.simUrl());
  const sim::Scene scene = robot::demoScene();
  s.loadScene(scene);
  const robot::TablePose target{-0.40, 0.10, 30.0 * M_PI / 180.0};
  const robot::PlaceResult r = robot::pickAndPlace(c, s, scene, "box", target);
  EXPECT_TRUE(r.success);
  EXPECT_LT(r.position_error_m, 0.01);
  EXPECT_LT(r.orientation_error_deg, 5.0);
}

TEST(HilTcp, CuttingTheLinkMidMoveStopsTheArmInBound) {
  SimProcess sim(options());
  robot::Joints target = robot::homeJoints();
  target[0] += 2.5;  // a long move: the link is cut halfway
  link::Telemetry at_cut;
  {
    link::LinkClient c;
    c.open(sim.linkUrl());
    robot::Robot r(c);
    link::Envelope env;
    for (double v : target) env.mutable_joint_move()->add_position_rad(static_cast<float>(v));
    ASSERT_EQ(c.command(env).result(), link::RESULT_OK);
    const uint64_t t0 = r.telemetry().time_us();
    at_cut = c.waitTelemetry([&](const link::Telemetry& t) { return t.time_us() > t0 + 800000; }, 20.0,
                             "0.8 s of motion");
    EXPECT_EQ(at_cut.motion(), link::MOTION_JOINT_MOVE);
    c.close();  // the host vanishes: no more heartbeats
  }
  // Let 0.6 s of firmware time pass in silence (asked of the sim endpoint, not the link).
  link::SimClient clock(sim.simUrl());
  while (clock.getTime_us() < at_cut.time_us() + 600000) {
  }
  // A new host finds the arm stopped by the watchdog, short of the target.
  link::LinkClient c2;
  c2.open(sim.linkUrl());
  robot::Robot r2(c2);
  const link::Telemetry t = c2.waitTelemetry(
      [](const link::Telemetry& t) { return t.motion() != link::MOTION_STOPPING && std::abs(t.velocity_rad_s(0)) < 0.01; },
      20.0, "the arm at rest");
  EXPECT_TRUE(t.faults() & (1u << link::FAULT_WATCHDOG)) << "faults " << t.faults();
  EXPECT_EQ(t.motion(), link::MOTION_FAULT);
  const double travelled = t.position_rad(0) - at_cut.position_rad(0);
  // Braking from at most 1.575 rad/s at 1.5 rad/s^2 takes 0.83 rad; 250 ms of silence at
  // that speed 0.4 rad more; host reaction time adds little at 2x.
  EXPECT_LT(travelled, 1.6);
  EXPECT_LT(t.position_rad(0), target[0] - 0.05);
  const auto s = c2.status();
  EXPECT_TRUE(s.faults() & (1u << link::FAULT_WATCHDOG));
}

TEST(HilTcp, TenThousandCorruptFramesAreCountedAndTheLinkRecovers) {
  SimProcess sim(options());
  {
    auto raw = link::openTransport(link::parseLinkUrl(sim.linkUrl()), 5.0);
    std::mt19937 rng(2024);
    std::vector<uint8_t> bytes;
    for (int i = 0; i < 10000; ++i) {
      const size_t n = 1 + rng() % 300;
      for (size_t k = 0; k < n; ++k) bytes.push_back(static_cast<uint8_t>(1 + rng() % 255));
      bytes.push_back(0x00);  // each one frame, so each lands in exactly one counter
    }
    raw->writeAll(bytes.data(), bytes.size(), 60.0);
  }
  link::LinkClient c;
  c.open(sim.linkUrl());
  // The firmware has read everything before it answered our Hello (one stream, in order).
  const link::Status s = c.status();
  const auto& k = s.link();
  const uint64_t dropped = k.bad_crc() + k.bad_cobs() + k.oversize() + k.truncated() +
                           k.decode_error() + k.unknown_body();
  EXPECT_EQ(dropped, 10000u) << k.DebugString();
  EXPECT_EQ(s.faults(), 0u);
  robot::Robot r(c);
  robot::Joints q = robot::homeJoints();
  q[5] += 0.3;
  r.moveJoints(q);  // and it still moves
}

TEST(HilTcp, TelemetryAt1kHzFor60sOfFirmwareTimeLosesNoFrame) {
  // Paced at 2x, so a host descheduled for a moment on a busy machine cannot overflow the
  // firmware's 256 KiB transmit queue (1.5 s of 1 kHz telemetry).
  SimProcess sim(options());
  link::LinkClient c;
  c.open(sim.linkUrl());
  link::Envelope cfg;
  cfg.mutable_telemetry_config()->set_telemetry_hz(1000);
  ASSERT_EQ(c.command(cfg).result(), link::RESULT_OK);
  // Recording starts first, so the frame that fixes t0 and every later one is kept.
  c.startRecording();
  const uint64_t t0 = c.waitTelemetry([](const link::Telemetry&) { return true; }, 10.0).time_us();
  c.waitTelemetry([&](const link::Telemetry& t) { return t.time_us() >= t0 + 60000000; }, 600.0,
                  "60 s of firmware time");
  const auto rec = c.stopRecording();
  std::vector<uint64_t> times;
  for (const auto& t : rec)
    if (t.time_us() >= t0 && t.time_us() <= t0 + 60000000) times.push_back(t.time_us());
  ASSERT_EQ(times.size(), 60001u);  // one frame per millisecond, both ends included
  for (size_t i = 1; i < times.size(); ++i)
    ASSERT_EQ(times[i] - times[i - 1], 1000u) << "gap at sample " << i;
  EXPECT_EQ(c.counters().seq_gaps, 0u);
  EXPECT_EQ(c.status().link().tx_dropped(), 0u);
}

TEST(HilTcp, GloveSamplesStreamAt30HzWithFourSensors) {
  SimProcess sim(options());
  link::LinkClient c;
  c.open(sim.linkUrl());
  std::mutex mu;
  std::vector<link::GloveSample> got;
  const int id = c.subscribe([&](const link::Envelope& e) {
    if (!e.has_glove()) return;
    std::lock_guard<std::mutex> l(mu);
    got.push_back(e.glove());
  });
  link::Envelope cfg;
  cfg.mutable_telemetry_config()->set_telemetry_hz(100);
  cfg.mutable_telemetry_config()->set_glove(true);
  ASSERT_EQ(c.command(cfg).result(), link::RESULT_OK);
  const uint64_t t0 = c.waitTelemetry([](const link::Telemetry&) { return true; }, 10.0).time_us();
  c.waitTelemetry([&](const link::Telemetry& t) { return t.time_us() > t0 + 2000000; }, 30.0, "2 s");
  c.unsubscribe(id);
  std::lock_guard<std::mutex> l(mu);
  ASSERT_GE(got.size(), 55u);  // 30 Hz for 2 s
  ASSERT_LE(got.size(), 65u);
  for (size_t i = 1; i < got.size(); ++i) {
    ASSERT_EQ(got[i].sensors_size(), 4);
    const double dt = (got[i].time_us() - got[i - 1].time_us()) * 1e-6;
    EXPECT_NEAR(dt, 1.0 / 30.0, 0.0015);
    for (const auto& s : got[i].sensors())
      EXPECT_NEAR(s.qw() * s.qw() + s.qx() * s.qx() + s.qy() * s.qy() + s.qz() * s.qz(), 1.0, 1e-3);
  }
}

/// A fixture model of n straight lines along the first n axes (n <= 3: axes repeat after).
fixture::FixtureModel lines(int n, uint32_t schema_hash) {
  fixture::FixtureModel m;
  m.set_schema_hash(schema_hash);
  m.set_kernel_sigma(2.0f);
  m.set_sigmoid_sigma(0.5f);
  m.set_xi(0.8f);
  m.set_dead_zone_m(0.02f);
  for (int i = 0; i < n; ++i) {
    auto* s = m.add_states();
    for (int k = 0; k < 3; ++k) s->add_direction(k == i % 3 ? 1.0f : 0.0f);
    for (int j = 0; j < n; ++j) {
      s->add_coefficients(j == i ? 8.0f : -8.0f);
      for (int k = 0; k < 3; ++k) s->add_support_vectors(k == j % 3 ? 1.0f + float(j / 3) : 0.0f);
    }
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m.add_transition(i == j ? 0.7f : 0.3f / float(n - 1));
  for (int i = 0; i < n; ++i) m.add_initial(1.0f / float(n));
  return m;
}

fixture::FixtureModel twoLines(uint32_t schema_hash) { return lines(2, schema_hash); }

TEST(HilTcp, FixtureModelUploadIsCheckedAndRefusalsAreClear) {
  SimProcess sim(options());
  link::LinkClient c;
  c.open(sim.linkUrl());
  // A model serialized by libprotobuf on the host, decoded by nanopb in the firmware.
  robot::uploadFixtureModel(c, twoLines(proto::kFixtureSchemaHash));
  link::Envelope t;
  t.mutable_teleop()->set_enable(true);
  t.mutable_teleop()->set_use_fixture(true);
  EXPECT_EQ(c.command(t).result(), link::RESULT_OK);  // needs a loaded model
  const link::Telemetry tel = c.waitTelemetry([](const link::Telemetry& x) { return x.motion() == link::MOTION_TELEOP; },
                                              10.0, "teleoperation");
  EXPECT_EQ(tel.state_probability_size(), 2);
  EXPECT_FLOAT_EQ(tel.fixturing_factor(), 0.5f);
  t.mutable_teleop()->set_enable(false);
  EXPECT_EQ(c.command(t).result(), link::RESULT_OK);
  try {
    robot::uploadFixtureModel(c, twoLines(proto::kFixtureSchemaHash ^ 0x10));
    FAIL() << "a model of another schema was stored";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fixture model refused"), std::string::npos) << e.what();
  }
  EXPECT_THROW(robot::uploadModel(c, robot::kFixtureModelKind, std::string(70000, 'x')), Error);
  try {
    robot::uploadModel(c, robot::kFixtureModelKind, std::string(2000, '\x42'));
    FAIL() << "garbage was stored as a model";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("refused"), std::string::npos) << e.what();
  }
}

/// The value of the firmware's parameter name, by GetParam and its ParamValue.
float paramValue(link::LinkClient& c, const std::string& name) {
  std::mutex mu;
  std::optional<float> value;
  link::ScopedSubscription sub(c, c.subscribe([&](const link::Envelope& e) {
    if (e.has_param_value() && e.param_value().name() == name) {
      std::lock_guard<std::mutex> lock(mu);
      value = e.param_value().value();
    }
  }));
  link::Envelope g;
  g.mutable_get_param()->set_name(name);
  c.send(g);
  for (int i = 0; i < 200; ++i) {
    {
      std::lock_guard<std::mutex> lock(mu);
      if (value) return *value;
    }
    c.status();  // one round trip: the ParamValue was sent before this Status
  }
  throw Error("no ParamValue for " + name);
}

TEST(HilTcp, AFirmwareKilledMidMotionAndMidUploadComesBackWithItsParametersAndModel) {
  const std::string store = ::testing::TempDir() + "/restart_store_" + std::to_string(::getpid()) + ".bin";
  std::remove(store.c_str());
  SimProcessOptions o = options();
  o.extra_args = {"--store", store};
  {
    SimProcess first(o);
    link::LinkClient c;
    c.open(first.linkUrl());
    link::Envelope sp;
    sp.mutable_set_param()->set_name("watchdog_ms");
    sp.mutable_set_param()->set_value(400.0f);
    sp.mutable_set_param()->set_persist(true);
    ASSERT_EQ(c.command(sp).result(), link::RESULT_OK);
    robot::uploadFixtureModel(c, twoLines(proto::kFixtureSchemaHash));  // committed
    // Mid-upload: the first chunk of a four-line model, and no more.
    std::string image;
    ASSERT_TRUE(lines(4, proto::kFixtureSchemaHash).SerializeToString(&image));
    ASSERT_GT(image.size(), 256u) << "the second model must take more than one chunk";
    link::Envelope chunk;
    auto* ch = chunk.mutable_model_chunk();
    ch->set_kind(robot::kFixtureModelKind);
    ch->set_total_size(uint32_t(image.size()));
    ch->set_offset(0);
    ch->set_data(image.substr(0, 256));
    ch->set_total_crc32(wire::crc32(reinterpret_cast<const uint8_t*>(image.data()), image.size()));
    ASSERT_EQ(c.command(chunk).result(), link::RESULT_OK);
    // Mid-motion: a long joint move, killed while the arm moves.
    const link::Telemetry now = c.waitTelemetry([](const link::Telemetry& t) { return t.position_rad_size() == 6; },
                                                10.0, "telemetry");
    link::Envelope jm;
    for (int j = 0; j < 6; ++j) jm.mutable_joint_move()->add_position_rad(now.position_rad(j) + (j == 0 ? 1.5f : 0.0f));
    ASSERT_EQ(c.command(jm).result(), link::RESULT_OK);
    c.waitTelemetry([](const link::Telemetry& t) { return t.motion() == link::MOTION_JOINT_MOVE && t.velocity_rad_s(0) > 0.2f; },
                    10.0, "the arm moving");
    first.kill();
  }
  SimProcess second(o);  // the same store, as a board powered up again
  link::LinkClient c;
  c.open(second.linkUrl());  // the host reconnects to the restarted firmware
  const link::Status s = c.status();
  EXPECT_EQ(s.motion(), link::MOTION_IDLE) << "a restarted firmware does not resume a motion";
  EXPECT_EQ(s.faults(), 0u);
  EXPECT_FLOAT_EQ(paramValue(c, "watchdog_ms"), 400.0f);
  // The committed two-line model, not the four-line one that was half uploaded.
  link::Envelope t;
  t.mutable_teleop()->set_enable(true);
  t.mutable_teleop()->set_use_fixture(true);
  ASSERT_EQ(c.command(t).result(), link::RESULT_OK);
  const link::Telemetry tel = c.waitTelemetry([](const link::Telemetry& x) { return x.motion() == link::MOTION_TELEOP; },
                                              10.0, "teleoperation");
  EXPECT_EQ(tel.state_probability_size(), 2);
  std::remove(store.c_str());
}

TEST(HilPty, HandshakeAndMoveOverAPseudoTerminal) {
  SimProcess sim(options("serial:pty"));
  EXPECT_EQ(sim.linkUrl().rfind("serial:/dev/pts/", 0), 0u) << sim.linkUrl();
  link::LinkClient c;
  EXPECT_TRUE(c.open(sim.linkUrl()).accepted());
  robot::Robot r(c, 50);
  robot::Joints q = robot::homeJoints();
  q[0] -= 0.3;
  r.moveJoints(q);
  EXPECT_NEAR(r.telemetry().position_rad(0), q[0], 5e-3);
}

}  // namespace
}  // namespace apprentice::hil
