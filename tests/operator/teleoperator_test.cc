// The simulated operator against a kinematic end effector that follows the hand exactly (the
// Teleop mapping at scale 1 without fixture): convergence to the path, the reaction delay,
// determinism per seed, the done and timeout flags, segment start times and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/error.h"
#include "host/fixture/synthetic_operator.h"
#include "sim/operator/teleoperator.h"

namespace apprentice::sim {
namespace {

using Eigen::Vector3d;
using Path = std::vector<Vector3d>;

Path narrow() { return fixture::narrowWorkspaceWaypoints(); }

/// Steps the operator at the glove's 30 Hz; the EE is the hand displacement from its origin
/// added to ee0, optionally through a `lag_s` pure transport delay (a slow arm).
struct KinematicLoop {
  Path path;
  Vector3d ee, ee0, hand0;
  std::unique_ptr<Teleoperator> op;
  std::vector<Vector3d> ee_log, hand_log;
  std::vector<double> t_log;
  double t = 0.0;
  // Share of the hand's motion sideways to the operator's current segment that the EE
  // follows (an ideal fixture on the right line; 1: the EE follows the hand exactly).
  double sideways = 1.0;
  Vector3d hand_prev;

  KinematicLoop(Path p, const TeleoperatorOptions& o, uint64_t seed, Vector3d start_offset = Vector3d::Zero())
      : path(std::move(p)) {
    ee0 = path.front() + start_offset;
    ee = ee0;
    op = std::make_unique<Teleoperator>(path, o, seed, [this] { return ee; });
    hand0 = op->hand_m();
    hand_prev = hand0;
  }
  void step() {
    hal::SensorPose s[hal::kGloveSensors];
    ASSERT_TRUE(op->poseAt(t, s));
    const Vector3d hand(s[0].position_m[0], s[0].position_m[1], s[0].position_m[2]);
    if (sideways == 1.0) {
      ee = ee0 + (hand - hand0);
    } else {
      const int seg = op->segment();
      const Vector3d d = (path[seg + 1] - path[seg]).normalized();
      const Vector3d dh = hand - hand_prev;
      ee += d * d.dot(dh) + sideways * (dh - d * d.dot(dh));
    }
    hand_prev = hand;
    ee_log.push_back(ee);
    hand_log.push_back(hand);
    t_log.push_back(t);
    t += 1.0 / 30.0;
  }
  void runUntilDone(double max_s) {
    while (!op->done() && t < max_s) step();
  }
  double rmsDeviation() const {
    double s2 = 0;
    for (const auto& p : ee_log) s2 += std::pow(fixture::distanceToPath_m(path, p), 2);
    return std::sqrt(s2 / ee_log.size());
  }
};

TeleoperatorOptions quiet() {
  TeleoperatorOptions o;
  o.drift_m_s = 0.0;
  o.tremor_m = 0.0;
  o.speed_variation = 0.0;
  return o;
}

TEST(Teleoperator, WithoutDisturbanceFollowsThePathAndStopsAtTheEnd) {
  const TeleoperatorOptions o = quiet();
  KinematicLoop k(narrow(), o, 1);
  k.runUntilDone(60);
  ASSERT_TRUE(k.op->done());
  EXPECT_FALSE(k.op->timedOut());
  EXPECT_LT((k.ee - narrow().back()).norm(), 0.015);
  // Corner cutting and the reaction delay's overshoot only: within a couple of cm.
  double worst = 0;
  for (const auto& p : k.ee_log) worst = std::max(worst, fixture::distanceToPath_m(k.path, p));
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(k.rmsDeviation(), 0.006);
  // 0.95 m at the default speed, plus the slowdown at the end.
  const double nominal = 0.95 / o.speed_m_s;
  EXPECT_GT(k.op->endTime_s(), nominal);
  EXPECT_LT(k.op->endTime_s(), nominal + 3.0);
  EXPECT_NEAR(k.op->progress_m(), k.op->pathLength_m(), 0.016);
  EXPECT_EQ(k.op->segment(), 3);
  // Segment starts: increasing, one per segment, about when the carrot passes each corner
  // (lookahead before the seen EE reaches it).
  const auto& starts = k.op->segmentStartTimes_s();
  ASSERT_EQ(starts.size(), 4u);
  EXPECT_EQ(starts[0], 0.0);
  const double corner[3] = {0.30, 0.50, 0.75};  // arc length at the corners
  for (int j = 1; j < 4; ++j) {
    EXPECT_GT(starts[j], starts[j - 1]);
    EXPECT_NEAR(starts[j], (corner[j - 1] - o.lookahead_m) / o.speed_m_s, 0.6) << "segment " << j;
  }
  // When done the hand holds still.
  const Vector3d hand = k.op->hand_m();
  for (int i = 0; i < 30; ++i) k.step();
  EXPECT_LT((k.op->hand_m() - hand).norm(), 1e-12);
  EXPECT_TRUE(k.op->done());
}

TEST(Teleoperator, SteersBackToThePathFromAnOffset) {
  KinematicLoop k(narrow(), quiet(), 1, Vector3d(0.0, 0.0, 0.03));  // starts 3 cm above the line
  k.runUntilDone(60);
  ASSERT_TRUE(k.op->done());
  // Deviation shrinks like exp(-gain t) once the delay has passed: from 2 s on (before the
  // first corner), under 5 mm.
  for (size_t i = 0; i < k.t_log.size(); ++i) {
    if (k.t_log[i] > 2.0 && k.t_log[i] < 2.3) {
      EXPECT_LT(fixture::distanceToPath_m(k.path, k.ee_log[i]), 0.005) << "at " << k.t_log[i];
    }
  }
}

TEST(Teleoperator, ReactionDelayIsVisibleInWhenTheCorrectionStarts) {
  // Starting off the line, the hand only starts to steer back once the operator has seen
  // the EE (nothing is seen before the first sample, then it is seen `delay` late); a step in
  // the EE is reacted to exactly `delay` later.
  for (double delay : {0.1, 0.3}) {
    TeleoperatorOptions o = quiet();
    o.reaction_delay_s = delay;
    Path p = {{0, 0, 0}, {1, 0, 0}};
    Vector3d ee(0.2, 0, 0);
    Teleoperator op(p, o, 1, [&] { return ee; });
    hal::SensorPose s[hal::kGloveSensors];
    double t = 0;
    double reacted_at = -1;
    for (int i = 0; i < 60; ++i, t += 1.0 / 30) {
      if (t >= 0.5 - 1e-9) ee = Vector3d(0.2, 0.05, 0);  // the EE jumps 5 cm sideways at 0.5 s
      op.poseAt(t, s);
      if (reacted_at < 0 && op.desiredVelocity_m_s().y() < -1e-6) reacted_at = t;
    }
    ASSERT_GT(reacted_at, 0) << delay;
    EXPECT_GE(reacted_at, 0.5 + delay - 1e-9) << delay;
    EXPECT_LT(reacted_at, 0.5 + delay + 1.0 / 30 + 1e-9) << delay;
  }
}

TEST(Teleoperator, PredictionExtrapolatesTheSeenEndEffector) {
  // An EE gliding along the line at 0.1 m/s: without prediction the operator sees it where it
  // was `delay` ago; with full prediction where it is now.
  for (double prediction : {0.0, 1.0}) {
    TeleoperatorOptions o = quiet();
    o.prediction = prediction;
    Vector3d ee(0, 0, 0);
    Teleoperator op({{0, 0, 0}, {1, 0, 0}}, o, 1, [&] { return ee; });
    hal::SensorPose s[hal::kGloveSensors];
    double t = 0;
    for (int i = 0; i < 30; ++i, t += 1.0 / 30) {
      ee = Vector3d(0.1 * t, 0, 0);
      op.poseAt(t, s);
    }
    const double now = 0.1 * (t - 1.0 / 30);
    const double expected = prediction == 0.0 ? now - 0.1 * o.reaction_delay_s : now;
    EXPECT_NEAR(op.seenEe_m().x(), expected, 1e-9) << prediction;
  }
}

TEST(Teleoperator, SameSeedSameMotionOtherSeedOtherMotion) {
  TeleoperatorOptions o;
  KinematicLoop a(narrow(), o, 7), b(narrow(), o, 7), c(narrow(), o, 8);
  for (int i = 0; i < 200; ++i) {
    a.step();
    b.step();
    c.step();
  }
  double same = 0, other = 0;
  for (size_t i = 0; i < a.hand_log.size(); ++i) {
    same = std::max(same, (a.hand_log[i] - b.hand_log[i]).norm());
    other = std::max(other, (a.hand_log[i] - c.hand_log[i]).norm());
  }
  EXPECT_EQ(same, 0.0);
  EXPECT_GT(other, 0.005);
}

TEST(Teleoperator, DefaultDisturbanceGivesAHumanDeviationAndStillCompletes) {
  // Without a fixture the default person wanders off the line by a centimetre or two (the
  // issue's "about 2 cm"), mostly slow drift: the sample-to-sample hand jitter stays at the
  // millimetre level so the 2 cm dead zone is not fired by noise.
  double rms_sum = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    KinematicLoop k(narrow(), TeleoperatorOptions{}, seed);
    k.runUntilDone(60);
    ASSERT_TRUE(k.op->done()) << seed;
    EXPECT_FALSE(k.op->timedOut());
    const double rms = k.rmsDeviation();
    EXPECT_GT(rms, 0.004) << seed;
    EXPECT_LT(rms, 0.03) << seed;
    rms_sum += rms;
    // Jitter: second difference of the hand position (white part), RMS per axis.
    double j2 = 0;
    for (size_t i = 2; i < k.hand_log.size(); ++i)
      j2 += (k.hand_log[i] - 2 * k.hand_log[i - 1] + k.hand_log[i - 2]).squaredNorm() / 3;
    EXPECT_LT(std::sqrt(j2 / (k.hand_log.size() - 2)), 0.004) << seed;
  }
  EXPECT_GT(rms_sum / 5, 0.006);
  EXPECT_LT(rms_sum / 5, 0.025);
}

TEST(Teleoperator, CrossoverAdaptationRaisesTheSteeringGainWhenTheEndEffectorAnswersLess) {
  // A straight +y line and an EE that follows only a quarter of the hand's sideways motion
  // (a hard fixture along y). The person estimates that responsiveness from what they see
  // against what they feel, and steers back harder; without adaptation they do not.
  const Path line = {{0.40, -0.30, 0.10}, {0.40, 0.30, 0.10}};
  double rms_adapted = 0, rms_fixed = 0;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    TeleoperatorOptions adapted;
    KinematicLoop a(line, adapted, seed);
    a.sideways = 0.25;
    a.runUntilDone(60);
    ASSERT_TRUE(a.op->done()) << seed;
    EXPECT_GT(a.op->responsiveness(), 0.2) << seed;
    EXPECT_LT(a.op->responsiveness(), 0.4) << seed;
    rms_adapted += a.rmsDeviation();

    TeleoperatorOptions fixed;
    fixed.adaptation_time_s = 0.0;
    KinematicLoop f(line, fixed, seed);
    f.sideways = 0.25;
    f.runUntilDone(60);
    ASSERT_TRUE(f.op->done()) << seed;
    EXPECT_EQ(f.op->responsiveness(), 1.0);
    rms_fixed += f.rmsDeviation();

    // The EE follows the hand one to one: the estimate stays near 1.
    KinematicLoop one(line, adapted, seed);
    one.runUntilDone(60);
    EXPECT_GT(one.op->responsiveness(), 0.85) << seed;
  }
  EXPECT_LT(rms_adapted, 0.8 * rms_fixed);
}

TEST(Teleoperator, CrossoverAdaptationIgnoresTheTurns) {
  // The same ideal fixture on the narrow path's four lines. In a turn, the EE's motion
  // sideways to the new line is its motion along the old one, which it follows one to one:
  // read as sideways response, every corner would push the estimate toward 1 and the person
  // would steer back softly just when the corner's overshoot needs it.
  auto worst = [](double settle_s) {
    double w = 0;
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      TeleoperatorOptions o;
      o.adaptation_settle_s = settle_s;
      KinematicLoop k(narrow(), o, seed);
      k.sideways = 0.25;
      while (!k.op->done() && k.t < 60) {
        k.step();
        if (k.t > 2.0) w = std::max(w, k.op->responsiveness());
      }
      EXPECT_TRUE(k.op->done()) << seed;
    }
    return w;
  };
  EXPECT_LT(worst(TeleoperatorOptions{}.adaptation_settle_s), 0.45);
  EXPECT_GT(worst(0.0), 0.6);  // what the settle time is for
}

TEST(Teleoperator, TimesOutWhenTheEndEffectorNeverMoves) {
  TeleoperatorOptions o = quiet();
  o.timeout_s = 2.0;
  Vector3d ee = narrow().front();
  Teleoperator op(narrow(), o, 1, [&] { return ee; });
  hal::SensorPose s[hal::kGloveSensors];
  double t = 0;
  for (int i = 0; i < 90; ++i, t += 1.0 / 30) op.poseAt(t, s);
  EXPECT_TRUE(op.done());
  EXPECT_TRUE(op.timedOut());
  EXPECT_FALSE(op.active());
  EXPECT_NEAR(op.endTime_s(), 2.0, 1.0 / 30 + 1e-9);
  // The default timeout: 3 x nominal (0.95 m at the default speed) + 10 s.
  Teleoperator d(narrow(), quiet(), 1, [&] { return ee; });
  EXPECT_NEAR(d.timeout_s(), 3 * 0.95 / TeleoperatorOptions{}.speed_m_s + 10, 1e-9);
}

TEST(Teleoperator, StopHoldsTheHand) {
  KinematicLoop k(narrow(), quiet(), 1);
  for (int i = 0; i < 30; ++i) k.step();
  k.op->stop();
  const Vector3d hand = k.op->hand_m();
  for (int i = 0; i < 30; ++i) k.step();
  EXPECT_EQ((k.op->hand_m() - hand).norm(), 0.0);
  EXPECT_FALSE(k.op->active());
  EXPECT_FALSE(k.op->done());
  EXPECT_TRUE(k.op->stopped());
}

TEST(Teleoperator, PalmDownAndFingertipsAtFixedOffsets) {
  KinematicLoop k(narrow(), TeleoperatorOptions{}, 3);
  hal::SensorPose a[hal::kGloveSensors], b[hal::kGloveSensors];
  k.op->poseAt(0.0, a);
  k.op->poseAt(1.0, b);
  for (int s = 0; s < hal::kGloveSensors; ++s) {
    EXPECT_EQ(a[s].quaternion[0], 0.0);
    EXPECT_EQ(a[s].quaternion[1], 1.0);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(b[s].position_m[i] - b[0].position_m[i], a[s].position_m[i] - a[0].position_m[i], 1e-12);
  }
  // Fingertips below the back of the hand (palm down).
  for (int s = 1; s < hal::kGloveSensors; ++s) EXPECT_LT(a[s].position_m[2], a[0].position_m[2]);
}

TEST(Teleoperator, FollowsAPathThatFoldsBackOnItselfInOrder) {
  // The obstacle detour: up, along, down, along; the segment never jumps ahead to a nearby
  // later segment.
  const Path detour = {{0.40, -0.20, 0.10}, {0.40, -0.10, 0.10}, {0.40, -0.10, 0.18},
                       {0.40, 0.00, 0.18},  {0.40, 0.00, 0.10},  {0.40, 0.10, 0.10},
                       {0.40, 0.10, 0.30},  {0.65, 0.10, 0.30},  {0.65, 0.10, 0.10}};
  KinematicLoop k(detour, TeleoperatorOptions{}, 2);
  int last_segment = 0;
  while (!k.op->done() && k.t < 60) {
    k.step();
    EXPECT_GE(k.op->segment(), last_segment);
    EXPECT_LE(k.op->segment(), last_segment + 1);
    last_segment = k.op->segment();
  }
  ASSERT_TRUE(k.op->done());
  EXPECT_FALSE(k.op->timedOut());
  EXPECT_EQ(k.op->segmentStartTimes_s().size(), detour.size() - 1);
  EXPECT_LT(k.rmsDeviation(), 0.03);
}

void expectError(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Teleoperator, RejectsBadPathsAndOptions) {
  auto ee = [] { return Vector3d::Zero(); };
  auto make = [&](Path p, TeleoperatorOptions o = {}) { Teleoperator t(std::move(p), o, 1, ee); };
  expectError([&] { make({{0, 0, 0}}); }, "at least 2 points");
  expectError([&] { make({}); }, "at least 2 points");
  expectError([&] { make({{0, 0, 0}, {NAN, 0, 0}}); }, "point 1");
  expectError([&] { make({{0, 0, 0}, {0, INFINITY, 0}}); }, "not finite");
  expectError([&] { make({{0, 0, 0}, {0, 0, 0.1}, {0, 0, 0.1}}); }, "point 2 repeats point 1");
  expectError([&] { make({{0, 0, 0}, {100, 0, 0}}); }, "10 m");
  auto bad = [&](auto set, const std::string& field) {
    TeleoperatorOptions o;
    set(o);
    expectError([&] { make(narrow(), o); }, field);
  };
  bad([](auto& o) { o.speed_m_s = 0; }, "speed_m_s");
  bad([](auto& o) { o.speed_m_s = 2; }, "speed_m_s");
  bad([](auto& o) { o.speed_m_s = NAN; }, "speed_m_s");
  bad([](auto& o) { o.speed_variation = -0.1; }, "speed_variation");
  bad([](auto& o) { o.reaction_delay_s = 3; }, "reaction_delay_s");
  bad([](auto& o) { o.correction_gain_per_s = -1; }, "correction_gain_per_s");
  bad([](auto& o) { o.lookahead_m = 0; }, "lookahead_m");
  bad([](auto& o) { o.drift_m_s = INFINITY; }, "drift_m_s");
  bad([](auto& o) { o.drift_time_s = 0; }, "drift_time_s");
  bad([](auto& o) { o.tremor_m = 0.5; }, "tremor_m");
  bad([](auto& o) { o.glove_noise_m = -1e-3; }, "glove_noise_m");
  bad([](auto& o) { o.timeout_s = -1; }, "timeout_s");
  bad([](auto& o) { o.prediction = 1.5; }, "prediction");
  bad([](auto& o) { o.adaptation_time_s = -1; }, "adaptation_time_s");
  bad([](auto& o) { o.adaptation_floor = 0; }, "adaptation_floor");
  bad([](auto& o) { o.adaptation_floor = NAN; }, "adaptation_floor");
  bad([](auto& o) { o.adaptation_settle_s = 6; }, "adaptation_settle_s");
  expectError([&] { Teleoperator t(narrow(), {}, 1, nullptr); }, "position source");
}

TEST(Teleoperator, AbsentProtoFieldsTakeTheDefaultsSetOnesAreTakenAsTheyAre) {
  OperatorOptions p;
  const TeleoperatorOptions d = TeleoperatorOptions::fromProto(p);
  const TeleoperatorOptions ref;
  EXPECT_EQ(d.speed_m_s, ref.speed_m_s);
  EXPECT_EQ(d.reaction_delay_s, ref.reaction_delay_s);
  EXPECT_EQ(d.drift_m_s, ref.drift_m_s);
  EXPECT_EQ(d.glove_noise_m, ref.glove_noise_m);
  EXPECT_EQ(d.adaptation_time_s, ref.adaptation_time_s);
  EXPECT_EQ(d.remnant_ratio, 0.0);
  EXPECT_EQ(d.timeout_s, 0.0);
  p.set_speed_m_s(0.07);
  p.set_reaction_delay_s(0.25);
  p.set_drift_m_s(0.0);           // zero is a value: no drift
  p.set_adaptation_time_s(0.0);   // the adaptation off
  p.set_remnant_ratio(0.3);
  const TeleoperatorOptions s = TeleoperatorOptions::fromProto(p);
  EXPECT_EQ(s.speed_m_s, 0.07);
  EXPECT_EQ(s.reaction_delay_s, 0.25);
  EXPECT_EQ(s.drift_m_s, 0.0);
  EXPECT_EQ(s.adaptation_time_s, 0.0);
  EXPECT_EQ(s.remnant_ratio, 0.3);
  // toProto sets every field, and reads back the same.
  const OperatorOptions all = s.toProto();
  EXPECT_TRUE(all.has_end_gain_per_s() && all.has_adaptation_settle_s() && all.has_remnant_time_s());
  EXPECT_EQ(TeleoperatorOptions::fromProto(all).toProto().SerializeAsString(), all.SerializeAsString());
  p.set_speed_m_s(0.0);
  expectError([&] { TeleoperatorOptions::fromProto(p); }, "speed_m_s");
  p.set_speed_m_s(0.1);
  p.set_lookahead_m(-0.01);
  expectError([&] { TeleoperatorOptions::fromProto(p); }, "lookahead_m");
  p.set_lookahead_m(NAN);
  expectError([&] { TeleoperatorOptions::fromProto(p); }, "lookahead_m");
  p.clear_lookahead_m();
  p.set_remnant_ratio(3);
  expectError([&] { TeleoperatorOptions::fromProto(p); }, "remnant_ratio");
}

TEST(Teleoperator, TheRemnantGrowsWithTheOperatorsOutput) {
  // The same person on the same straight path, without and with a remnant: the hand's
  // sideways wander grows with the remnant, and a remnant of zero leaves the hand as it was.
  auto sideways = [](double remnant, double speed) {
    TeleoperatorOptions o;
    o.drift_m_s = 0.0;
    o.tremor_m = 0.0;
    o.remnant_ratio = remnant;
    o.speed_m_s = speed;
    o.speed_variation = 0.0;
    Eigen::Vector3d ee(0.4, -0.2, 0.1);
    const std::vector<Eigen::Vector3d> path{{0.4, -0.2, 0.1}, {0.4, 0.4, 0.1}};
    Teleoperator t(path, o, 5, [&] { return ee; });
    hal::SensorPose s[hal::kGloveSensors];
    Eigen::Vector3d last = t.hand_m();
    double sum2 = 0;
    int n = 0;
    for (int i = 0; i < 90; ++i) {
      t.poseAt(i / 30.0, s);
      const Eigen::Vector3d step = t.hand_m() - last;
      last = t.hand_m();
      ee += step;  // a tool that follows the hand one to one
      if (i > 0) {
        sum2 += step.x() * step.x() + step.z() * step.z();
        ++n;
      }
    }
    return std::sqrt(sum2 / n);
  };
  EXPECT_LT(sideways(0.0, 0.12), 1e-4);
  const double small = sideways(0.3, 0.12), slow = sideways(0.3, 0.06);
  EXPECT_GT(small, 10 * sideways(0.0, 0.12));
  EXPECT_GT(sideways(0.6, 0.12), 1.5 * small);
  EXPECT_LT(slow, 0.75 * small);  // proportional to the output, not a fixed noise
}

}  // namespace
}  // namespace apprentice::sim
