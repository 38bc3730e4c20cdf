// The firmware's on-line fixture (fw::VirtualFixture: float, fixed storage) against the host
// reference (fixture::VirtualFixture, double) on the same hand samples, with the estimate at
// every sample (StateUpdate::kPerSample, the firmware's fixture.per_sample = 1): dead-zone
// steps are observe(), the samples in between preview() with the step so far, as
// Firmware::observeHand does. Probabilities, states and k must agree.
#include <gtest/gtest.h>
#include <pb_decode.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/core/virtual_fixture.h"
#include "host/fixture/fixture_training.h"
#include "host/fixture/synthetic_operator.h"
#include "host/fixture/virtual_fixture.h"
#include "proto/schema_hash.h"

namespace apprentice {
namespace {

TEST(fixture_robot_firmware_agreement, PerSampleEstimateMatchesTheHostReference) {
  std::vector<fixture::Demonstration> demos;
  for (int d = 1; d <= 5; ++d)
    demos.push_back(fixture::syntheticDemonstration(fixture::narrowWorkspaceWaypoints(), {}, 1000 + d));
  const fixture::FixtureModel model = fixture::trainFixtureModel(demos);
  ASSERT_EQ(model.states_size(), 4);
  const std::string image = model.SerializeAsString();
  static fw::VirtualFixture fw_vf;  // 66 KB: not on the stack
  pb_istream_t in = pb_istream_from_buffer(reinterpret_cast<const pb_byte_t*>(image.data()), image.size());
  ASSERT_EQ(fw_vf.load(in, proto::kFixtureSchemaHash), hal::Status::kOk);
  fixture::VirtualFixture host(model, fixture::StateUpdate::kPerSample);

  // The obstacle path (a detour the model never saw), with a rest in the middle.
  fixture::Demonstration run = fixture::syntheticDemonstration(fixture::obstacleWorkspaceWaypoints(), {}, 77);
  const fixture::MotionSample rest = run.samples[run.samples.size() / 2];
  run.samples.insert(run.samples.begin() + static_cast<long>(run.samples.size() / 2), 30, rest);
  const double delta = model.dead_zone_m();
  Eigen::Vector3d stored = run.samples.front().position_m;
  double t = 0, worst = 0;
  int steps = 0, previews = 0, changes = 0, last_state = -1;
  for (size_t i = 0; i < run.samples.size(); ++i) {
    fixture::MotionSample s = run.samples[i];
    s.time_s = t += 1.0 / 30;
    const fixture::FixtureEstimate& e = host.observe(s);
    if (i == 0) continue;
    const Eigen::Vector3d moved = s.position_m - stored;
    const double share = moved.norm() / delta;
    ASSERT_EQ(e.observed, share > 0) << t;
    ASSERT_EQ(e.step, share >= 1) << t;
    if (!e.observed) continue;
    const Eigen::Vector3d d = moved.normalized();
    const float x[3] = {static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z())};
    if (e.step) {
      fw_vf.observe(x);
      stored = s.position_m;
      ++steps;
    } else {
      fw_vf.preview(x, static_cast<float>(share));
      ++previews;
    }
    for (int k = 0; k < 4; ++k)
      worst = std::max(worst, static_cast<double>(std::abs(fw_vf.probabilities()[k] - e.state_probabilities(k))));
    EXPECT_NEAR(fw_vf.fixturingFactor(), e.k, 1e-3) << t;
    if (e.probability > 0.55) {
      EXPECT_EQ(fw_vf.state(), e.state) << t;
    }
    changes += e.state != last_state;
    last_state = e.state;
  }
  std::printf("%d dead-zone steps, %d estimates in between, %d state changes, largest difference in p %.2g\n", steps,
              previews, changes, worst);
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(steps, 40);
  EXPECT_GT(previews, 2 * steps);  // most samples fall between two dead-zone steps
  EXPECT_GE(changes, 5);           // the detour and the trained lines
}

}  // namespace
}  // namespace apprentice
