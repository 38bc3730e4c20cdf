// The simulated board's HAL devices: clock, arm, gripper, glove playback, flash-like store,
// and the pacer's arithmetic (never its sleeping: no timing assertions).
#include "hal/hal.h"
#include "sim/board/sim_nv_store.h"
#include "sim/glove/sim_glove.h"
#include "sim/robot/sim_arm.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/error.h"
#include "sim/glove/glove_samples.h"
#include "sim/board/pacer.h"

namespace apprentice::sim {
namespace {

class ManualClock : public hal::Clock {
 public:
  uint64_t micros() const override { return now_us; }
  uint64_t now_us = 0;
};

class NullLink : public hal::ByteLink {
 public:
  size_t read(uint8_t*, size_t) override { return 0; }
  size_t writable() const override { return 1024; }
  size_t write(const uint8_t*, size_t n) override { return n; }
};

std::string tempPath(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/apprentice_sim_test_" + std::to_string(::getpid()) +
         "_" + name;
}

TEST(HalArm, ReadsTheWorldAndRejectsBadTorques) {
  SimWorld w;
  SimClock clock(w);
  SimArm arm(w);
  hal::JointState js;
  ASSERT_EQ(arm.read(js), hal::Status::kOk);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(js.position_rad[i], ur5::kHome_rad[i], 1e-12);
  double tau[6] = {0, 0, 0, 0, 0, NAN};
  EXPECT_EQ(arm.writeTorques(tau), hal::Status::kInvalid);
  tau[5] = 0;
  EXPECT_EQ(arm.writeTorques(tau), hal::Status::kOk);
  w.step();
  w.step();
  EXPECT_EQ(clock.micros(), 2000u);
  ASSERT_EQ(arm.read(js), hal::Status::kOk);
  double q[6];
  w.jointPositions(q);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(js.position_rad[i], q[i]);
  hal::JointLimits lim;
  ASSERT_EQ(arm.limits(2, lim), hal::Status::kOk);
  EXPECT_DOUBLE_EQ(lim.position_max_rad, ur5::kPi);
  EXPECT_DOUBLE_EQ(lim.position_min_rad, -ur5::kPi);
  EXPECT_DOUBLE_EQ(lim.velocity_max_rad_s, 3.15);
  EXPECT_DOUBLE_EQ(lim.torque_max_nm, 150);
  ASSERT_EQ(arm.limits(5, lim), hal::Status::kOk);
  EXPECT_DOUBLE_EQ(lim.torque_max_nm, 28);
  EXPECT_DOUBLE_EQ(lim.position_max_rad, 2 * ur5::kPi);
  EXPECT_EQ(arm.limits(6, lim), hal::Status::kInvalid);
  EXPECT_EQ(arm.limits(-1, lim), hal::Status::kInvalid);
}

TEST(HalGripper, LimitsAndCommands) {
  SimWorld w;
  SimGripper g(w);
  hal::GripperLimits lim;
  ASSERT_EQ(g.limits(lim), hal::Status::kOk);
  EXPECT_DOUBLE_EQ(lim.width_max_m, 0.085);
  EXPECT_DOUBLE_EQ(lim.force_max_n, 100);
  EXPECT_EQ(g.writeForce(NAN), hal::Status::kInvalid);
  EXPECT_EQ(g.writeForce(-50), hal::Status::kOk);
  for (int k = 0; k < 20; ++k) w.step();
  hal::GripperReading r;
  ASSERT_EQ(g.read(r), hal::Status::kOk);
  EXPECT_LT(r.width_m, 0.085);
  EXPECT_LT(r.velocity_m_s, 0.0);  // closing
  EXPECT_EQ(r.force_n, 0.0);       // nothing between the jaws
}

hal::SensorPose at(double x, double y, double z) {
  hal::SensorPose p{{x, y, z}, {1, 0, 0, 0}};
  return p;
}

TEST(HalGlove, SamplesAtThirtyHertzOfSimTime) {
  ManualClock clock;
  SimGlove glove(clock, 7);
  int samples = 0;
  uint64_t last_t = 0;
  for (clock.now_us = 0; clock.now_us < 1000000; clock.now_us += 1000) {
    hal::GloveReading r;
    const hal::Status st = glove.read(r);
    if (st == hal::Status::kNoData) continue;
    ASSERT_EQ(st, hal::Status::kOk);
    if (samples > 0) {
      EXPECT_GE(r.time_us - last_t, 33333u);
      EXPECT_LE(r.time_us - last_t, 33334u);
    }
    EXPECT_LE(r.time_us, clock.now_us);
    last_t = r.time_us;
    ++samples;
  }
  EXPECT_EQ(samples, 30);
  hal::GloveReading r;
  clock.now_us = 999999;
  EXPECT_EQ(glove.read(r), hal::Status::kNoData);  // sample 30 is due at 1 s, not before
  clock.now_us = 1000000;
  ASSERT_EQ(glove.read(r), hal::Status::kOk);
  EXPECT_EQ(r.time_us, 1000000u);
  clock.now_us = 0;  // a clock that went back: sampling starts over instead of going silent
  ASSERT_EQ(glove.read(r), hal::Status::kOk);
  EXPECT_EQ(r.time_us, 0u);
}

TEST(HalGlove, BuiltInMotionMovesSlowlyOverTheTable) {
  ManualClock clock;
  SimGlove glove(clock, 1, 0.0);
  double min_x = 1, max_x = -1, max_step = 0, prev[3] = {0, 0, 0};
  bool first = true;
  for (clock.now_us = 0; clock.now_us <= 8000000; clock.now_us += 1000) {
    hal::GloveReading r;
    if (glove.read(r) != hal::Status::kOk) continue;
    const double* p = r.sensor[0].position_m;
    min_x = std::min(min_x, p[0]);
    max_x = std::max(max_x, p[0]);
    EXPECT_GT(p[2], 0.1);  // above the table
    if (!first) max_step = std::max(max_step, std::hypot(p[0] - prev[0], p[1] - prev[1]));
    for (int k = 0; k < 3; ++k) prev[k] = p[k];
    first = false;
    // Fingertips stay within a hand's reach of the back of the hand.
    for (int s = 1; s < 4; ++s) {
      const double* f = r.sensor[s].position_m;
      EXPECT_LT(std::hypot(f[0] - p[0], f[1] - p[1], f[2] - p[2]), 0.25);
    }
  }
  EXPECT_GT(max_x - min_x, 0.15);  // it really moves
  EXPECT_LT(max_step, 0.02);      // slowly: under 2 cm per 1/30 s
}

TEST(HalGlove, NoiseIsSeededGaussianOfTheRequestedSize) {
  std::vector<HandKeyframe> still(1);
  still[0].time_s = 0;
  for (int s = 0; s < 4; ++s) still[0].sensor[s] = at(-0.4, 0.1 * s, 0.3);
  auto run = [&](uint64_t seed, std::vector<double>& xs) {
    ManualClock clock;
    SimGlove glove(clock, seed, 0.015);
    glove.load(std::make_unique<KeyframeHandMotion>(still));
    for (clock.now_us = 0; clock.now_us < 60000000; clock.now_us += 33334) {
      hal::GloveReading r;
      if (glove.read(r) == hal::Status::kOk) xs.push_back(r.sensor[2].position_m[1]);
    }
  };
  std::vector<double> a, b, c;
  run(3, a);
  run(3, b);
  run(4, c);
  ASSERT_GT(a.size(), 1500u);
  EXPECT_EQ(a, b);  // same seed, same noise
  EXPECT_NE(a, c);
  double mean = 0, var = 0;
  for (double v : a) mean += v;
  mean /= a.size();
  for (double v : a) var += (v - mean) * (v - mean);
  const double sd = std::sqrt(var / (a.size() - 1));
  EXPECT_NEAR(mean, 0.2, 0.002);
  EXPECT_NEAR(sd, 0.015, 0.0015);
}

// The tracker model: each sensor's absolute error has the model's total std, but most of it
// is shared, so a fingertip's position relative to the back of the hand is much steadier
// than either; the slow errors are correlated from sample to sample.
TEST(HalGlove, TrackerNoiseIsMostlySharedBetweenSensorsAndSlow) {
  std::vector<HandKeyframe> still(1);
  still[0].time_s = 0;
  for (int s = 0; s < 4; ++s) still[0].sensor[s] = at(-0.4, 0.1 * s, 0.3);
  ManualClock clock;
  SimGlove glove(clock, 5, 0.015);
  const GloveNoise model;
  glove.setTrackerNoise(model);
  EXPECT_EQ(glove.noise_m(), 0.0);
  ASSERT_TRUE(glove.trackerNoise().has_value());
  glove.load(std::make_unique<KeyframeHandMotion>(still));
  std::vector<double> abs_err, rel_err;
  for (clock.now_us = 0; clock.now_us < 300000000; clock.now_us += 33334) {
    hal::GloveReading r;
    if (glove.read(r) != hal::Status::kOk) continue;
    abs_err.push_back(r.sensor[2].position_m[1] - 0.2);
    rel_err.push_back((r.sensor[2].position_m[1] - r.sensor[0].position_m[1]) - 0.2);
    const double* q = r.sensor[0].quaternion;
    ASSERT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-9);
  }
  auto sd = [](const std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x;
    m /= v.size();
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  };
  ASSERT_GT(abs_err.size(), 8000u);
  EXPECT_NEAR(sd(abs_err), model.sensorAxisSigma(), 0.25 * model.sensorAxisSigma());
  // Relative: two sensors' own slow errors and jitter, sqrt(2 (4^2 + 1.5^2)) = 6.0 mm.
  EXPECT_NEAR(sd(rel_err), std::sqrt(2 * (0.004 * 0.004 + 0.0015 * 0.0015)), 0.0012);
  // Lag-one correlation of the absolute error: exp(-dt / tau) of the slow part.
  double num = 0, den = 0;
  for (size_t i = 1; i < abs_err.size(); ++i) num += abs_err[i] * abs_err[i - 1];
  for (double x : abs_err) den += x * x;
  EXPECT_GT(num / den, 0.85);
  // White noise again on request; bad models are refused and change nothing.
  glove.setNoise(0.01);
  EXPECT_FALSE(glove.trackerNoise().has_value());
  GloveNoise bad;
  bad.correlation_time_s = 0;
  EXPECT_THROW(glove.setTrackerNoise(bad), Error);
  bad = GloveNoise{};
  bad.sensor_sigma_m = -1;
  EXPECT_THROW(glove.setTrackerNoise(bad), Error);
  EXPECT_EQ(glove.noise_m(), 0.01);
}

TEST(HalGlove, KeyframesAreInterpolatedAndValidated) {
  std::vector<HandKeyframe> f(2);
  f[0].time_s = 0;
  f[1].time_s = 2;
  for (int s = 0; s < 4; ++s) {
    f[0].sensor[s] = at(0, 0, 0);
    f[1].sensor[s] = at(0.2, 0, 0);
    // 90 degrees about z at the end.
    f[1].sensor[s].quaternion[0] = std::cos(ur5::kPi / 4);
    f[1].sensor[s].quaternion[3] = std::sin(ur5::kPi / 4);
  }
  KeyframeHandMotion m(f);
  hal::SensorPose out[4];
  ASSERT_TRUE(m.poseAt(1.0, out));
  EXPECT_NEAR(out[1].position_m[0], 0.1, 1e-12);
  EXPECT_NEAR(out[1].quaternion[0], std::cos(ur5::kPi / 8), 1e-9);  // halfway: 45 degrees
  EXPECT_NEAR(out[1].quaternion[3], std::sin(ur5::kPi / 8), 1e-9);
  EXPECT_FALSE(m.poseAt(2.5, out));  // over: holds the last pose
  EXPECT_NEAR(out[0].position_m[0], 0.2, 1e-12);

  auto bad = f;
  bad[1].time_s = 0;
  EXPECT_THROW(KeyframeHandMotion{bad}, Error);
  bad = f;
  bad[0].sensor[2].quaternion[0] = 2;
  EXPECT_THROW(KeyframeHandMotion{bad}, Error);
  bad = f;
  bad[1].sensor[0].position_m[1] = NAN;
  EXPECT_THROW(KeyframeHandMotion{bad}, Error);
  EXPECT_THROW(KeyframeHandMotion{std::vector<HandKeyframe>{}}, Error);
  ManualClock clock;
  EXPECT_THROW(SimGlove(clock, 1, -0.01), Error);
}

TEST(HalGlove, NoiseCanBeChangedWhilePlaying) {
  std::vector<HandKeyframe> still(1);
  still[0].time_s = 0;
  for (int s = 0; s < 4; ++s) still[0].sensor[s] = at(-0.4, 0.1 * s, 0.3);
  ManualClock clock;
  SimGlove glove(clock, 5, 0.015);
  glove.load(std::make_unique<KeyframeHandMotion>(still));
  glove.setNoise(0.0);
  EXPECT_EQ(glove.noise_m(), 0.0);
  for (clock.now_us = 0; clock.now_us < 1000000; clock.now_us += 33334) {
    hal::GloveReading r;
    if (glove.read(r) == hal::Status::kOk) {
      EXPECT_EQ(r.sensor[1].position_m[1], 0.1);  // exact
    }
  }
  EXPECT_THROW(glove.setNoise(-1e-3), Error);
  EXPECT_THROW(glove.setNoise(NAN), Error);
  EXPECT_EQ(glove.noise_m(), 0.0);  // a refused setting changes nothing
}

TEST(GloveSamples, HalReadingsBecomeGloveSamplesAndBack) {
  hal::GloveReading r{};
  r.time_us = 1234;
  for (int s = 0; s < 4; ++s) {
    r.sensor[s].position_m[0] = s;
    r.sensor[s].position_m[2] = 0.1 + 1e-9 * s;
    r.sensor[s].quaternion[0] = 0.6;
    r.sensor[s].quaternion[3] = 0.8;
  }
  const link::GloveSample g = toProto(r);
  ASSERT_EQ(g.sensors_size(), 4);
  EXPECT_EQ(g.time_us(), 1234u);
  EXPECT_DOUBLE_EQ(g.sensors(3).x_m(), 3.0);
  EXPECT_DOUBLE_EQ(g.sensors(2).qw(), 0.6);
  EXPECT_DOUBLE_EQ(g.sensors(2).qz(), 0.8);
  const hal::SensorPose back = fromProto(g.sensors(2));
  EXPECT_EQ(back.position_m[2], r.sensor[2].position_m[2]);  // doubles: nothing is lost
  EXPECT_EQ(back.quaternion[3], 0.8);
}

TEST(GlovePlayback, RecordingsBecomeKeyframesRelativeToTheFirstFrame) {
  grasp::GloveRecording rec;
  for (int i = 0; i < 3; ++i) {
    link::GloveSample* f = rec.add_frames();
    f->set_time_us(5000000 + 33333 * static_cast<uint64_t>(i));
    for (int s = 0; s < 4; ++s) {
      link::Pose* p = f->add_sensors();
      p->set_x_m(0.01 * i);
      p->set_y_m(0.1 * s);
      p->set_qw(1.0);
    }
  }
  const std::vector<HandKeyframe> k = keyframesFromRecording(rec);
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[0].time_s, 0.0);
  EXPECT_NEAR(k[2].time_s, 0.066666, 1e-9);
  EXPECT_EQ(k[2].sensor[0].position_m[0], 0.02);
  EXPECT_EQ(k[1].sensor[3].position_m[1], 0.1 * 3);
  EXPECT_EQ(k[1].sensor[3].quaternion[0], 1.0);
  KeyframeHandMotion motion(k);  // valid for playback
  hal::SensorPose out[4];
  EXPECT_TRUE(motion.poseAt(0.05, out));

  grasp::GloveRecording three = rec;
  three.mutable_frames(1)->mutable_sensors()->RemoveLast();
  try {
    keyframesFromRecording(three);
    FAIL() << "three sensors accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 1 has 3 sensors"), std::string::npos) << e.what();
  }
  grasp::GloveRecording back = rec;
  back.mutable_frames(2)->set_time_us(1);
  EXPECT_THROW(keyframesFromRecording(back), Error);
}

TEST(HalNvStore, BehavesLikeNorFlashAndPersists) {
  const std::string path = tempPath("nv.bin");
  std::remove(path.c_str());
  {
    SimNvStore nv(path, 8192, 4096);
    EXPECT_EQ(nv.size(), 8192u);
    EXPECT_EQ(nv.sectorSize(), 4096u);
    uint8_t buf[4];
    ASSERT_EQ(nv.read(4094, buf, 4), hal::Status::kOk);
    for (uint8_t b : buf) EXPECT_EQ(b, 0xFF);  // a new store is erased
    const uint8_t a[2] = {0xF0, 0x3C};
    ASSERT_EQ(nv.write(100, a, 2), hal::Status::kOk);
    const uint8_t b2[2] = {0x0F, 0xFF};
    ASSERT_EQ(nv.write(100, b2, 2), hal::Status::kOk);  // programming only clears bits
    ASSERT_EQ(nv.read(100, buf, 2), hal::Status::kOk);
    EXPECT_EQ(buf[0], 0x00);
    EXPECT_EQ(buf[1], 0x3C);
    const uint8_t c[3] = {1, 2, 3};
    ASSERT_EQ(nv.write(5000, c, 3), hal::Status::kOk);
    EXPECT_EQ(nv.write(8190, c, 3), hal::Status::kInvalid);
    EXPECT_EQ(nv.read(8192, buf, 1), hal::Status::kInvalid);
    EXPECT_EQ(nv.eraseSector(8192), hal::Status::kInvalid);
    // A power cut after 2 of 3 bytes.
    nv.cutPowerAfter(2);
    const uint8_t d[3] = {0x11, 0x22, 0x33};
    EXPECT_EQ(nv.write(200, d, 3), hal::Status::kError);
    ASSERT_EQ(nv.read(200, buf, 3), hal::Status::kOk);
    EXPECT_EQ(buf[0], 0x11);
    EXPECT_EQ(buf[1], 0x22);
    EXPECT_EQ(buf[2], 0xFF);
  }
  {
    SimNvStore nv(path, 8192, 4096);  // written through: all of it is on disk
    uint8_t buf[3];
    ASSERT_EQ(nv.read(100, buf, 2), hal::Status::kOk);
    EXPECT_EQ(buf[0], 0x00);
    EXPECT_EQ(buf[1], 0x3C);
    ASSERT_EQ(nv.read(200, buf, 3), hal::Status::kOk);
    EXPECT_EQ(buf[1], 0x22);
    ASSERT_EQ(nv.eraseSector(150), hal::Status::kOk);  // first sector only
    ASSERT_EQ(nv.read(100, buf, 1), hal::Status::kOk);
    EXPECT_EQ(buf[0], 0xFF);
    ASSERT_EQ(nv.read(5000, buf, 3), hal::Status::kOk);
    EXPECT_EQ(buf[2], 3);
  }
  EXPECT_THROW(SimNvStore(path, 4096, 4096), Error);  // the file has another size
  EXPECT_THROW(SimNvStore(path, 8000, 4096), Error);  // not whole sectors
  EXPECT_THROW(SimNvStore("/nonexistent-dir/x/nv.bin"), Error);
  std::remove(path.c_str());
}

TEST(Pacing, DeadlinesScaleWithTheSpeedup) {
  Pacer unpaced(0.0);
  EXPECT_FALSE(unpaced.paced());
  EXPECT_FALSE(Pacer(-1).paced());
  EXPECT_FALSE(Pacer(NAN).paced());
  unpaced.wait(123456789);  // returns at once whatever the sim time
  Pacer fast(1000.0);
  ASSERT_TRUE(fast.paced());
  fast.wait(5000);  // sets the reference
  const auto d0 = fast.deadline(5000), d1 = fast.deadline(5000 + 2000000);
  EXPECT_EQ(std::chrono::duration_cast<std::chrono::microseconds>(d1 - d0).count(), 2000);
  Pacer two(2.0);
  two.wait(0);
  EXPECT_EQ(std::chrono::duration_cast<std::chrono::milliseconds>(two.deadline(1000000) -
                                                                  two.deadline(0))
                .count(),
            500);
}

// The firmware's view: only the hal::Hal it is handed. A joint PD with gravity compensation
// written against the HAL, in lockstep with the world, moves the wrist 0.3 rad and holds it;
// a grip command through the HAL closes the jaws. Unpaced (speedup 0), as tests run.
TEST(HalDevices, LockstepServoThroughTheHal) {
  const std::string path = tempPath("lockstep.bin");
  std::remove(path.c_str());
  SimWorld w;
  SimClock clock(w);
  SimArm arm(w);
  SimGripper gripper(w);
  SimGlove glove(clock);
  SimNvStore store(path);
  NullLink link;
  hal::Hal h{clock, link, store, {&arm, &gripper, &glove}, "sim-ur5"};
  Pacer pacer(0.0);
  hal::JointState js;
  ASSERT_EQ(h.devices.arm->read(js), hal::Status::kOk);
  double target[6];
  for (int i = 0; i < 6; ++i) target[i] = js.position_rad[i];
  target[5] += 0.3;
  const double kp[6] = {600, 600, 400, 60, 60, 20}, kd[6] = {40, 40, 25, 3, 3, 1};
  int glove_samples = 0;
  while (h.clock.micros() < 1500000) {
    // firmware.tick()
    ASSERT_EQ(h.devices.arm->read(js), hal::Status::kOk);
    double g[6], tau[6];
    w.gravityTorques(js.position_rad, g);  // stands in for the firmware's own model
    for (int i = 0; i < 6; ++i)
      tau[i] = kp[i] * (target[i] - js.position_rad[i]) - kd[i] * js.velocity_rad_s[i] + g[i];
    ASSERT_EQ(h.devices.arm->writeTorques(tau), hal::Status::kOk);
    ASSERT_EQ(h.devices.gripper->writeForce(-20), hal::Status::kOk);
    hal::GloveReading gr;
    if (h.devices.glove->read(gr) == hal::Status::kOk) ++glove_samples;
    w.step();
    pacer.wait(w.time_us());
  }
  ASSERT_EQ(h.devices.arm->read(js), hal::Status::kOk);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(js.position_rad[i], target[i], 5e-3) << i;
  hal::GripperReading gr;
  ASSERT_EQ(h.devices.gripper->read(gr), hal::Status::kOk);
  EXPECT_LT(gr.width_m, 1e-3);
  EXPECT_EQ(glove_samples, 45);  // 1.5 s at 30 Hz
  std::remove(path.c_str());
}

}  // namespace
}  // namespace apprentice::sim
