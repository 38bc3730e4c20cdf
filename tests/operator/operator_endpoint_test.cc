// The operator requests on apprentice-firmware's sim endpoint, over a real socket to the
// simulator process: start_operator validation (nothing changes on a bad request),
// get_operator and stop_operator, all times in firmware time.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>
#include <string>

#include "common/error.h"
#include "host/link/sim_client.h"
#include "host/robot/sim_process.h"

namespace apprentice::op_test {
namespace {

sim::SimRequest start(const std::vector<std::array<double, 3>>& pts, uint64_t seed = 1) {
  sim::SimRequest r;
  auto* s = r.mutable_start_operator();
  for (const auto& p : pts) {
    auto* v = s->add_path_m();
    v->set_x(p[0]);
    v->set_y(p[1]);
    v->set_z(p[2]);
  }
  s->set_seed(seed);
  return r;
}

sim::SimRequest simple(int which) {
  sim::SimRequest r;
  if (which == 0) r.set_get_operator(true);
  else r.set_stop_operator(true);
  return r;
}

std::string refusal(link::SimClient& c, const sim::SimRequest& r) {
  try {
    c.request(r);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(OperatorEndpoint, StartGetStopAndRefusals) {
  robot::SimProcessOptions o;
  o.speedup = 0.0;  // unpaced: only the sim endpoint is used, no link peer, no watchdog
  robot::SimProcess proc(o);
  link::SimClient c(proc.simUrl());

  // Before any operator: an empty status.
  sim::SimResponse none = c.request(simple(0));
  EXPECT_FALSE(none.operator_status().active());
  EXPECT_EQ(none.operator_status().start_us(), 0u);
  // Stopping without an operator only lets the hand rest.
  const sim::SimResponse rest = c.request(simple(1));
  EXPECT_TRUE(rest.ok());
  EXPECT_FALSE(rest.operator_status().active());

  // Refusals, each with a clear reason; none of them starts an operator.
  EXPECT_NE(refusal(c, start({{0.4, -0.2, 0.1}})).find("at least 2 points"), std::string::npos);
  EXPECT_NE(refusal(c, start({{0.4, -0.2, 0.1}, {0.4, NAN, 0.1}})).find("point 1"), std::string::npos);
  EXPECT_NE(refusal(c, start({{0.4, -0.2, 0.1}, {0.4, 0.1, 0.1}, {0.4, 0.1, 0.1}})).find("repeats"),
            std::string::npos);
  sim::SimRequest bad = start({{0.4, -0.2, 0.1}, {0.4, 0.1, 0.1}});
  bad.mutable_start_operator()->mutable_options()->set_speed_m_s(-0.1);
  EXPECT_NE(refusal(c, bad).find("speed_m_s"), std::string::npos);
  bad.mutable_start_operator()->mutable_options()->set_speed_m_s(0.1);
  bad.mutable_start_operator()->mutable_options()->set_glove_noise_m(INFINITY);
  EXPECT_NE(refusal(c, bad).find("glove_noise_m"), std::string::npos);
  EXPECT_EQ(c.request(simple(0)).operator_status().start_us(), 0u);

  // A good start. Nobody teleoperates, so the arm stays and the operator times out.
  sim::SimRequest good = start({{0.4, -0.2, 0.1}, {0.4, 0.1, 0.1}});
  good.mutable_start_operator()->mutable_options()->set_timeout_s(0.5);
  const sim::SimResponse started = c.request(good);
  const sim::OperatorStatus& s0 = started.operator_status();
  EXPECT_TRUE(s0.active());
  EXPECT_FALSE(s0.done());
  EXPECT_EQ(s0.segment(), 0u);
  EXPECT_EQ(s0.start_us(), started.time_us());
  ASSERT_EQ(s0.segment_start_us_size(), 1);
  EXPECT_EQ(s0.segment_start_us(0), s0.start_us());
  EXPECT_NEAR(s0.path_length_m(), 0.3, 1e-9);

  sim::OperatorStatus s;
  uint64_t now = 0;
  for (int i = 0; i < 2000 && !s.done(); ++i) {
    const sim::SimResponse r = c.request(simple(0));
    s = r.operator_status();
    now = r.time_us();
  }
  ASSERT_TRUE(s.done());
  EXPECT_TRUE(s.timed_out());
  EXPECT_FALSE(s.active());
  EXPECT_EQ(s.start_us(), s0.start_us());
  EXPECT_GE(s.end_us(), s.start_us() + 500000);
  EXPECT_LE(s.end_us(), s.start_us() + 500000 + 34000);  // the next 30 Hz glove sample
  EXPECT_LE(s.end_us(), now);

  // A new operator replaces it; stop_operator stops it without it being done.
  good.mutable_start_operator()->mutable_options()->set_timeout_s(0);
  const sim::OperatorStatus s1 = c.request(good).operator_status();
  EXPECT_TRUE(s1.active());
  EXPECT_GT(s1.start_us(), s.start_us());
  const sim::OperatorStatus s2 = c.request(simple(1)).operator_status();
  EXPECT_FALSE(s2.active());
  EXPECT_FALSE(s2.done());
  EXPECT_TRUE(s2.stopped());
  EXPECT_EQ(s2.start_us(), s1.start_us());

  // Playing a glove recording (here: back to the built-in motion) stops the operator too.
  EXPECT_TRUE(c.request(good).operator_status().active());
  sim::SimRequest play;
  play.mutable_play_glove();
  c.request(play);
  const sim::OperatorStatus s3 = c.request(simple(0)).operator_status();
  EXPECT_FALSE(s3.active());
  EXPECT_TRUE(s3.stopped());
  EXPECT_TRUE(c.request(simple(1)).ok());
}

}  // namespace
}  // namespace apprentice::op_test
