// The recording of a person's run: the telemetry and glove samples inside the run, the paths,
// and that fixture training takes it as a demonstration.
#include <gtest/gtest.h>

#include "host/fixture/fixture_training.h"
#include "host/fixture/scenario.h"
#include "host/fixture_robot/run_figures.h"
#include "host/teleop/person_teleop.h"
#include "tests/common/expect_error.h"

namespace apprentice::teleop {
namespace {

link::Telemetry telemetryAt(uint64_t us, const Eigen::Vector3d& p, uint32_t state = 0, float k = 0.5f) {
  link::Telemetry t;
  t.set_time_us(us);
  t.mutable_tool()->set_x_m(static_cast<float>(p.x()));
  t.mutable_tool()->set_y_m(static_cast<float>(p.y()));
  t.mutable_tool()->set_z_m(static_cast<float>(p.z()));
  t.set_fixture_state(state);
  t.set_fixturing_factor(k);
  t.add_state_probability(0.75f);
  t.add_state_probability(0.25f);
  return t;
}

link::GloveSample gloveAt(uint64_t us, const Eigen::Vector3d& p) {
  link::GloveSample g;
  g.set_time_us(us);
  auto* s = g.add_sensors();
  s->set_x_m(static_cast<float>(p.x()));
  s->set_y_m(static_cast<float>(p.y()));
  s->set_z_m(static_cast<float>(p.z()));
  return g;
}

TEST(TeleopPersonRun, KeepsTheSamplesOfTheRunInItsOwnTime) {
  std::vector<link::Telemetry> tel;
  std::vector<link::GloveSample> glove;
  for (int i = 0; i <= 30; ++i) {
    tel.push_back(telemetryAt(1'000'000 + 100'000 * i, {0.40 + 0.01 * i, -0.2, 0.1}));
    glove.push_back(gloveAt(1'000'000 + 100'000 * i, {-0.4 + 0.01 * i, 0.05, 0.25}));
  }
  // From 1.5 s to 3.5 s of firmware time: samples 5 to 25.
  const fixture::FixtureRun run = personRun(tel, glove, 1'500'000, 3'500'000, std::nullopt, false, 1.0);
  ASSERT_EQ(run.samples_size(), 21);
  EXPECT_DOUBLE_EQ(run.samples(0).time_s(), 0.0);
  EXPECT_NEAR(run.samples(20).time_s(), 2.0, 1e-9);
  EXPECT_NEAR(run.samples(0).tool_m().x_m(), 0.45, 1e-6);
  EXPECT_EQ(run.samples(0).state(), -1);  // no fixture
  EXPECT_EQ(run.samples(0).k(), 0.5);
  EXPECT_EQ(run.hand_size(), 21);
  EXPECT_NEAR(run.duration_s(), 2.0, 1e-9);
  EXPECT_EQ(run.start_time_us(), 1'500'000u);
  EXPECT_TRUE(run.completed());
  EXPECT_EQ(run.scenario(), "teleop");
  // Without a scenario the tool's start and end stand for the path.
  ASSERT_EQ(run.waypoints_m_size(), 2);
  EXPECT_NEAR(run.waypoints_m(1).x_m(), 0.65, 1e-6);
  EXPECT_EQ(run.followed_m_size(), 2);
  EXPECT_NO_THROW(fixture_robot::validateFixtureRun(run, "person"));
}

TEST(TeleopPersonRun, ScenarioPathsAndTheFixtureEstimateAreRecorded) {
  const fixture::Scenario sc = fixture::builtinScenario("obstacle");
  std::vector<link::Telemetry> tel{telemetryAt(10, {0.4, -0.2, 0.1}, 2, 0.3f), telemetryAt(20, {0.4, -0.19, 0.1}, 2, 0.3f)};
  const fixture::FixtureRun run = personRun(tel, {}, 0, 100, sc, true, 0);
  EXPECT_EQ(run.scenario(), "obstacle");
  EXPECT_EQ(run.waypoints_m_size(), static_cast<int>(sc.waypoints_m.size()));
  EXPECT_EQ(run.followed_m_size(), static_cast<int>(sc.detour_m.size()));
  EXPECT_EQ(run.samples(1).state(), 2);
  EXPECT_NEAR(run.samples(1).k(), 0.3, 1e-6);
  EXPECT_EQ(run.samples(1).state_probability_size(), 2);
  EXPECT_TRUE(run.fixture());
}

TEST(TeleopPersonRun, TooShortARunIsRefused) {
  std::vector<link::Telemetry> tel{telemetryAt(10, {0.4, -0.2, 0.1}), telemetryAt(500, {0.4, -0.2, 0.1})};
  apprentice::test::expectErrorNaming([&] { personRun(tel, {}, 0, 100, std::nullopt, false, 0); },
                                      "teleoperate for longer");
}

TEST(TeleopPersonRun, FixtureTrainingLearnsTheLinesOfAPersonsRun) {
  // A person's run along +y, then +z, then +x (10 cm each at 5 cm/s, 100 Hz telemetry, a
  // millimetre of hand tremor): the training finds a line state per direction.
  std::vector<link::Telemetry> tel;
  const Eigen::Vector3d dirs[3] = {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
  Eigen::Vector3d p(0.40, -0.20, 0.10);
  uint64_t us = 0;
  for (const auto& d : dirs)
    for (int i = 0; i < 200; ++i, us += 10'000) {
      p += d * 0.0005;
      const double wobble = 0.001 * std::sin(0.7 * static_cast<double>(us) * 1e-4);
      tel.push_back(telemetryAt(us, p + Eigen::Vector3d(wobble, -wobble, wobble)));
    }
  const fixture::FixtureRun run = personRun(tel, {}, 0, us, std::nullopt, false, 1.0);
  std::vector<fixture::Demonstration> demos{fixture_robot::runDemonstration(run)};
  fixture::FixtureTrainingReport rep;
  const fixture::FixtureModel model = fixture::trainFixtureModel(demos, {}, &rep);
  EXPECT_EQ(model.states_size(), 3);
}

}  // namespace
}  // namespace apprentice::teleop
