// Run figures, recordings, the host replay, the evaluation summary and the plot, on synthetic
// recordings whose answers are known by construction.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "common/files.h"
#include "host/fixture/fixture_training.h"
#include "host/fixture/scenario.h"
#include "host/fixture/synthetic_operator.h"
#include "host/fixture_robot/fixture_evaluation.h"
#include "host/fixture_robot/run_figures.h"
#include "host/fixture_robot/run_plot.h"

namespace apprentice::fixture_robot {
namespace {

using Vec = Eigen::Vector3d;

// A point at arc length s along a polyline.
Vec alongPath(const std::vector<Vec>& w, double s) {
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const double len = (w[i + 1] - w[i]).norm();
    if (s <= len) return w[i] + (w[i + 1] - w[i]) * (s / len);
    s -= len;
  }
  return w.back();
}

// Times at which a constant-speed traversal reaches each vertex.
std::vector<double> vertexTimes(const std::vector<Vec>& w, double speed) {
  std::vector<double> t{0};
  for (size_t i = 0; i + 1 < w.size(); ++i) t.push_back(t.back() + (w[i + 1] - w[i]).norm() / speed);
  return t;
}

// A recording at 100 Hz over [0, duration] with the given EE position, k and state.
FixtureRun makeRun(const fixture::Scenario& sc, double duration, bool fixture,
                   const std::function<Vec(double)>& ee, const std::function<double(double)>& k = nullptr,
                   const std::function<int(double)>& state = nullptr) {
  FixtureRun r;
  r.set_format_version(kFixtureRunFormatVersion);
  r.set_scenario(sc.name);
  for (const auto& p : sc.waypoints_m) *r.add_waypoints_m() = toRunPoint(p);
  for (const auto& p : sc.followedPath()) *r.add_followed_m() = toRunPoint(p);
  r.set_fixture(fixture);
  r.set_duration_s(duration);
  r.set_completed(true);
  const int n = static_cast<int>(std::lround(duration * 100));
  for (int i = 0; i <= n; ++i) {
    const double t = i * 0.01;
    auto* s = r.add_samples();
    s->set_time_s(t);
    *s->mutable_tool_m() = toRunPoint(ee(t));
    s->set_k(k ? k(t) : 0.5);
    s->set_state(state ? state(t) : -1);
  }
  return r;
}

fixture::Scenario line() {
  fixture::Scenario s;
  s.name = "line";
  s.waypoints_m = {{0.4, -0.2, 0.1}, {0.4, 0.1, 0.1}};
  return s;
}

TEST(fixture_robot_figures, RmsDeviationOfKnownOffsets) {
  const auto sc = line();
  // +-1 cm in x, alternating: RMS exactly 1 cm; the duration is the operator's.
  FixtureRun r = makeRun(sc, 3.0, false, [](double t) {
    const int i = static_cast<int>(std::lround(t * 100));
    return Vec(0.4 + (i % 2 ? 0.01 : -0.01), -0.2 + 0.1 * t, 0.1);
  });
  // A sample after the operator was done does not count.
  auto* late = r.add_samples();
  late->set_time_s(4.0);
  *late->mutable_tool_m() = toRunPoint(Vec(0.9, 0.0, 0.5));
  late->set_k(0.5);
  late->set_state(-1);
  ASSERT_NO_THROW(validateFixtureRun(r, "r"));
  RunFigures f = computeRunFigures(r);
  EXPECT_EQ(f.samples, 301);
  EXPECT_NEAR(f.rms_deviation_m, 0.01, 1e-12);
  EXPECT_NEAR(f.rms_from_followed_m, 0.01, 1e-12);
  EXPECT_NEAR(f.max_deviation_m, 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(f.duration_s, 3.0);
  EXPECT_TRUE(f.completed);
  EXPECT_FALSE(f.has_detour);
  EXPECT_DOUBLE_EQ(f.mean_k, 0.5);

  // 2 cm in z on every other sample, on the line otherwise: sqrt(151/301 * 4e-4).
  r = makeRun(sc, 3.0, false, [](double t) {
    const int i = static_cast<int>(std::lround(t * 100));
    return Vec(0.4, -0.2 + 0.1 * t, 0.1 + (i % 2 ? 0.0 : 0.02));
  });
  f = computeRunFigures(r);
  EXPECT_NEAR(f.rms_deviation_m, std::sqrt(151.0 / 301.0 * 4e-4), 1e-12);
  // Beyond the end of the line the distance is to the end point: (0.4, 0.13, 0.1) is 3 cm off.
  r = makeRun(sc, 1.0, false, [](double) { return Vec(0.4, 0.13, 0.1); });
  EXPECT_NEAR(computeRunFigures(r).rms_deviation_m, 0.03, 1e-12);
  r.set_timed_out(true);
  EXPECT_FALSE(computeRunFigures(r).completed);
}

// The obstacle scenario traversed exactly along its detour at 10 cm/s, with segment start
// times, k and states given: every detour figure is known.
struct Obstacle {
  fixture::Scenario sc = fixture::builtinScenario("obstacle");
  std::vector<double> vt = vertexTimes(sc.detour_m, 0.1);
  double T = vt.back();
  FixtureRun run(bool fixture, const std::function<double(double)>& k, const std::function<int(double)>& state) {
    FixtureRun r = makeRun(sc, T, fixture, [&](double t) { return alongPath(sc.detour_m, 0.1 * t); }, k, state);
    for (size_t i = 0; i + 1 < vt.size(); ++i) r.add_segment_start_s(vt[i]);
    return r;
  }
};

TEST(fixture_robot_figures, DetourFiguresOfAKnownRun) {
  Obstacle o;
  // Vertex times: 0, 1, 1.8, 2.8, 3.6, 4.6, 6.6, 9.1, 11.1.
  ASSERT_NEAR(o.vt[1], 1.0, 1e-9);
  ASSERT_NEAR(o.vt[4], 3.6, 1e-9);
  // k holds at 0.8, lets go 0.3 s after the lift starts, and holds again 0.5 s after the
  // operator is back on the +y line; the state on the way back down is -z until 4.4 s.
  const std::vector<Vec> dirs = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
  auto k = [](double t) { return t < 1.3 ? 0.8 : t < 4.1 ? 0.55 : 0.75; };
  auto state = [](double t) { return t < 1.0 ? 2 : t < 2.8 ? 0 : t < 4.4 ? 3 : 2; };
  FixtureRun r = o.run(true, k, state);
  RunFigures f = computeRunFigures(r);
  EXPECT_TRUE(f.has_detour);
  EXPECT_EQ(f.leave_segment, 1);   // the lift
  EXPECT_EQ(f.return_segment, 4);  // +y at 0.10 again
  EXPECT_NEAR(f.leave_time_s, 1.0, 1e-9);
  EXPECT_NEAR(f.return_time_s, 3.6, 1e-9);
  EXPECT_NEAR(f.k_drop_s, 0.3, 1e-6);
  EXPECT_TRUE(f.regained);
  EXPECT_NEAR(f.regain_s, 0.5, 1e-6);  // k only (no directions)
  EXPECT_TRUE(f.detour_completed);
  EXPECT_NEAR(f.detour_reach_m, 0.08, 1e-9);  // the 8 cm lift
  EXPECT_NEAR(f.rms_from_followed_m, 0.0, 1e-12);
  EXPECT_GT(f.rms_deviation_m, 0.02);
  EXPECT_NEAR(f.release_s, 0.3, 1e-6);  // without directions: k only
  // With the state directions, holding means k >= 0.7 on the +y state: from 4.4 s. The +y
  // line is let go when the state leaves it (+z at 1.0 s), before k falls.
  f = computeRunFigures(r, &dirs);
  EXPECT_TRUE(f.regained);
  EXPECT_NEAR(f.regain_s, 0.8, 1e-6);
  EXPECT_NEAR(f.k_drop_s, 0.3, 1e-6);
  EXPECT_NEAR(f.release_s, 0.0, 1e-6);
  // k stays at 0.65 through the lift but the HMM moves to the +z state at 1.2 s: the line is
  // let go after 0.2 s though k never falls to 0.6 there.
  f = computeRunFigures(
      o.run(true, [](double t) { return t < 1.2 ? 0.8 : t < 3.6 ? 0.65 : 0.75; },
            [](double t) { return t < 1.2 ? 2 : t < 2.8 ? 0 : t < 4.4 ? 3 : 2; }),
      &dirs);
  EXPECT_TRUE(std::isnan(f.k_drop_s));
  EXPECT_NEAR(f.release_s, 0.2, 1e-6);
  EXPECT_TRUE(f.state_agreement.empty());  // not judged on a detour

  // k never lets go, never holds again; without the fixture neither figure applies.
  f = computeRunFigures(o.run(true, [](double) { return 0.8; }, state));
  EXPECT_TRUE(std::isnan(f.k_drop_s));
  EXPECT_TRUE(std::isnan(f.release_s));  // no directions: a state change does not count
  f = computeRunFigures(o.run(true, [](double) { return 0.8; }, [](double) { return 2; }), &dirs);
  EXPECT_TRUE(std::isnan(f.release_s));  // held on the +y state throughout
  f = computeRunFigures(o.run(true, [](double t) { return t < 1.3 ? 0.8 : 0.55; }, state));
  EXPECT_NEAR(f.k_drop_s, 0.3, 1e-6);
  EXPECT_FALSE(f.regained);
  EXPECT_TRUE(std::isnan(f.regain_s));
  f = computeRunFigures(o.run(false, nullptr, nullptr));
  EXPECT_TRUE(std::isnan(f.k_drop_s));
  EXPECT_TRUE(std::isnan(f.release_s));
  EXPECT_FALSE(f.regained);
  EXPECT_TRUE(f.detour_completed);
}

TEST(fixture_robot_figures, DetourNotCompletedWhenHeldOnTheLineOrTimedOut) {
  Obstacle o;
  // The operator "completed", but the EE only rose 2 cm of the 8 cm lift: not done.
  FixtureRun r = makeRun(o.sc, o.T, true, [&](double t) {
    Vec p = alongPath(o.sc.detour_m, 0.1 * t);
    if (p.z() > 0.1 && p.y() < 0.05) p.z() = 0.1 + (p.z() - 0.1) * 0.25;
    return p;
  }, [](double) { return 0.8; });
  for (size_t i = 0; i + 1 < o.vt.size(); ++i) r.add_segment_start_s(o.vt[i]);
  RunFigures f = computeRunFigures(r);
  EXPECT_NEAR(f.detour_reach_m, 0.02, 1e-9);
  EXPECT_FALSE(f.detour_completed);
  // Whole detour flown, but the operator timed out.
  r = o.run(true, nullptr, nullptr);
  r.set_timed_out(true);
  EXPECT_FALSE(computeRunFigures(r).detour_completed);
}

TEST(fixture_robot_figures, RightStatesPerSegment) {
  const fixture::Scenario sc = fixture::builtinScenario("following");
  const auto vt = vertexTimes(sc.waypoints_m, 0.1);
  const std::vector<Vec> dirs = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
  const int seg_state[4] = {2, 0, 1, 3};  // +y, +z, +x, -z
  auto segAt = [&](double t) {
    int s = 0;
    while (s < 3 && t >= vt[s + 1]) ++s;
    return s;
  };
  // The state lags 0.3 s behind each turn.
  auto state = [&](double t) { return seg_state[segAt(std::max(0.0, t - 0.3))]; };
  FixtureRun r = makeRun(sc, vt.back(), true, [&](double t) { return alongPath(sc.waypoints_m, 0.1 * t); },
                         [](double) { return 0.8; }, state);
  for (int i = 0; i < 4; ++i) r.add_segment_start_s(vt[i]);
  RunFigures f = computeRunFigures(r, &dirs);
  ASSERT_EQ(f.state_agreement.size(), 4u);
  EXPECT_DOUBLE_EQ(f.state_agreement[0], 1.0);
  // Segment 2 (+z) lasts 2 s = 200 samples, 30 of which still show +y.
  EXPECT_NEAR(f.state_agreement[1], 170.0 / 200.0, 0.01);
  EXPECT_TRUE(f.right_states);
  // A model whose +x and +z states are swapped gets segments 2 and 3 wrong.
  const std::vector<Vec> swapped = {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 0, -1}};
  f = computeRunFigures(r, &swapped);
  EXPECT_FALSE(f.right_states);
  EXPECT_LT(f.state_agreement[1], 0.2);
}

TEST(fixture_robot_figures, RecordingValidationNamesTheField) {
  const auto sc = line();
  const FixtureRun good = makeRun(sc, 1.0, false, [](double t) { return Vec(0.4, -0.2 + 0.1 * t, 0.1); });
  auto expectBad = [&](const std::function<void(FixtureRun&)>& spoil, const char* fragment) {
    FixtureRun r = good;
    spoil(r);
    try {
      validateFixtureRun(r, "rec.pb");
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("rec.pb: ", 0), 0u) << m;
      EXPECT_NE(m.find(fragment), std::string::npos) << m;
    }
  };
  EXPECT_NO_THROW(validateFixtureRun(good, "rec.pb"));
  expectBad([](FixtureRun& r) { r.set_format_version(7); }, "format_version 7");
  expectBad([](FixtureRun& r) { r.mutable_waypoints_m()->RemoveLast(); }, "waypoints_m has 1 point");
  expectBad([](FixtureRun& r) { r.mutable_followed_m(0)->set_y_m(NAN); }, "followed_m point 0");
  expectBad([](FixtureRun& r) { r.mutable_samples()->DeleteSubrange(1, r.samples_size() - 1); }, "1 samples");
  expectBad([](FixtureRun& r) { r.mutable_samples(5)->set_time_s(0.01); }, "sample 5: time_s goes backwards");
  expectBad([](FixtureRun& r) { r.mutable_samples(3)->mutable_tool_m()->set_z_m(INFINITY); }, "sample 3: tool_m");
  expectBad([](FixtureRun& r) { r.mutable_samples(2)->set_k(1.5); }, "sample 2: k");
  expectBad([](FixtureRun& r) { r.mutable_samples(2)->set_state(-2); }, "sample 2: state");
  expectBad([](FixtureRun& r) { r.mutable_samples(2)->add_state_probability(2.0f); }, "sample 2: a state_probability");
  expectBad([](FixtureRun& r) { r.add_segment_start_s(0); r.add_segment_start_s(1); }, "2 segment start times for 1");
  expectBad([](FixtureRun& r) { r.set_duration_s(-1); }, "duration_s");
  expectBad([](FixtureRun& r) {
    auto* h = r.add_hand();
    h->set_time_s(0.5);
    auto* h2 = r.add_hand();
    h2->set_time_s(0.2);
  }, "hand sample 1: time_s goes backwards");

  // Files: round trip, and a file that is not a recording names its path.
  char dir[] = "/tmp/fixture_robot_figures_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/demo_1.pb";
  saveFixtureRun(path, good);
  const FixtureRun back = loadFixtureRun(path);
  EXPECT_EQ(back.samples_size(), good.samples_size());
  const fixture::Demonstration d = runDemonstration(back);
  ASSERT_EQ(d.samples.size(), static_cast<size_t>(good.samples_size()));
  EXPECT_DOUBLE_EQ(d.samples[50].time_s, 0.5);
  EXPECT_TRUE(d.samples[50].position_m.isApprox(Vec(0.4, -0.15, 0.1)));
  writeFileAtomic(path, "garbage that is no protobuf \x01\x02\x03");
  try {
    loadFixtureRun(path);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
  }
  EXPECT_THROW(loadFixtureRun(std::string(dir) + "/none.pb"), Error);
  std::remove(path.c_str());
  rmdir(dir);
}

fixture::FixtureModel narrowModel() {
  std::vector<fixture::Demonstration> demos;
  for (int d = 0; d < 5; ++d)
    demos.push_back(fixture::syntheticDemonstration(fixture::narrowWorkspaceWaypoints(), {}, 100 + d));
  return fixture::trainFixtureModel(demos);
}

TEST(fixture_robot_figures, ReplayFollowsTheLinesFromHandOrEndEffector) {
  const fixture::FixtureModel model = narrowModel();
  ASSERT_EQ(model.states_size(), 4);
  const auto sc = fixture::builtinScenario("following");
  const auto vt = vertexTimes(sc.waypoints_m, 0.08);
  FixtureRun r = makeRun(sc, vt.back(), false, [&](double t) { return alongPath(sc.waypoints_m, 0.08 * t); });
  FixtureReplay from_ee = replayFixture(r, model);
  EXPECT_FALSE(from_ee.from_hand);
  ASSERT_EQ(from_ee.state.size(), static_cast<size_t>(r.samples_size()));
  EXPECT_EQ(from_ee.state.front(), -1);  // nothing observed yet
  EXPECT_DOUBLE_EQ(from_ee.k.front(), 0.5);
  // Mid-segment the replay holds each line's state with k near xi = 0.8.
  for (int s = 0; s < 4; ++s) {
    const int i = static_cast<int>(std::lround(0.5 * (vt[s] + vt[s + 1]) * 100));
    const Vec d = (sc.waypoints_m[s + 1] - sc.waypoints_m[s]).normalized();
    const auto& st = model.states(from_ee.state[i]);
    EXPECT_GT(Vec(st.direction(0), st.direction(1), st.direction(2)).dot(d), 0.95) << "segment " << s;
    EXPECT_GT(from_ee.k[i], 0.7) << "segment " << s;
    EXPECT_EQ(from_ee.svm[i].size(), 4);
    EXPECT_NEAR(from_ee.hmm[i].sum(), 1.0, 1e-9);
  }
  // Hand samples that repeat the EE path at 30 Hz give the same states mid-segment.
  for (double t = 0; t <= vt.back(); t += 1.0 / 30) {
    auto* h = r.add_hand();
    h->set_time_s(t);
    *h->mutable_hand_m() = toRunPoint(alongPath(sc.waypoints_m, 0.08 * t));
  }
  FixtureReplay from_hand = replayFixture(r, model);
  EXPECT_TRUE(from_hand.from_hand);
  for (int s = 0; s < 4; ++s) {
    const int i = static_cast<int>(std::lround(0.5 * (vt[s] + vt[s + 1]) * 100));
    EXPECT_EQ(from_hand.state[i], from_ee.state[i]) << "segment " << s;
  }
}

TEST(fixture_robot_figures, EvaluationSummaryMeansAndShares) {
  auto run = [](const std::string& ex, bool fix, double rms, double dur, bool detour, double drop, bool regained) {
    ExperimentRun r;
    r.experiment = ex;
    r.fixture = fix;
    r.figures.rms_deviation_m = rms;
    r.figures.rms_from_followed_m = rms / 2;
    r.figures.duration_s = dur;
    r.figures.completed = true;
    r.figures.has_detour = detour;
    r.figures.k_drop_s = drop;
    r.figures.release_s = std::isfinite(drop) ? drop - 0.3 : NAN;  // let go 0.3 s before k fell
    r.figures.detour_completed = detour;
    r.figures.regained = regained;
    if (!detour) {
      r.figures.state_agreement = {1, 1, 1, 1};
      r.figures.right_states = fix;
    }
    return r;
  };
  SeedResult a, b;
  a.seed = 1;
  a.states = 4;
  b.seed = 2;
  b.states = 5;
  a.runs = {run("following", false, 0.02, 10, false, NAN, false), run("following", true, 0.01, 9, false, NAN, false),
            run("obstacle", true, 0.04, 16, true, 0.3, true)};
  b.runs = {run("following", false, 0.03, 12, false, NAN, false), run("following", true, 0.01, 11, false, NAN, false),
            run("obstacle", true, 0.05, 18, true, 0.7, false)};
  ExperimentRun failed;
  failed.experiment = "following";
  failed.fixture = false;
  failed.error = "link lost";
  b.runs.push_back(failed);
  const auto rows = summarizeEvaluation({a, b}, {"following", "obstacle"});
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].experiment, "following");
  EXPECT_FALSE(rows[0].fixture);
  EXPECT_EQ(rows[0].runs, 2);
  EXPECT_EQ(rows[0].failed, 1);
  EXPECT_NEAR(rows[0].mean_rms_m, 0.025, 1e-12);
  EXPECT_NEAR(rows[0].mean_rms_followed_m, 0.0125, 1e-12);
  EXPECT_NEAR(rows[0].mean_duration_s, 11, 1e-12);
  EXPECT_NEAR(rows[0].mean_states, 4.5, 1e-12);
  EXPECT_TRUE(std::isnan(rows[0].right_states));  // judged with the fixture only
  EXPECT_NEAR(rows[1].mean_rms_m, 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(rows[1].right_states, 1.0);
  EXPECT_EQ(rows[2].runs, 0);  // obstacle without fixture: none given
  EXPECT_TRUE(std::isnan(rows[2].mean_rms_m));
  const auto& ob = rows[3];
  EXPECT_EQ(ob.runs, 2);
  EXPECT_NEAR(ob.mean_k_drop_s, 0.5, 1e-12);
  EXPECT_NEAR(ob.max_k_drop_s, 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(ob.k_drop_within, 0.5);
  EXPECT_DOUBLE_EQ(ob.released_within, 1.0);  // 0.0 and 0.4 s
  EXPECT_DOUBLE_EQ(ob.detour_done, 1.0);
  EXPECT_DOUBLE_EQ(ob.regained, 0.5);
}

TEST(fixture_robot_figures, PlotDrawsThePathInStateColoursAndWritesAPng) {
  const fixture::FixtureModel model = narrowModel();
  const auto sc = fixture::builtinScenario("following");
  const auto vt = vertexTimes(sc.waypoints_m, 0.08);
  FixtureRun r = makeRun(sc, vt.back(), false, [&](double t) { return alongPath(sc.waypoints_m, 0.08 * t); });
  for (int i = 0; i < 4; ++i) r.add_segment_start_s(vt[i]);
  const FixtureReplay rep = replayFixture(r, model);
  RunPlotInput in;
  in.run = &r;
  in.replay = &rep;
  for (const auto& s : model.states()) in.directions.emplace_back(s.direction(0), s.direction(1), s.direction(2));
  in.title = "test";
  const cv::Mat img = drawRunPlot(in);
  EXPECT_EQ(img.cols, 1500);
  EXPECT_EQ(img.rows, 1100);
  // The path panels hold pixels of at least two state colours (blue-ish and green-ish).
  const cv::Mat top = img(cv::Rect(70, 70, 1340, 400));
  int blue = 0, green = 0;
  for (int y = 0; y < top.rows; ++y)
    for (int x = 0; x < top.cols; ++x) {
      const cv::Vec3b p = top.at<cv::Vec3b>(y, x);
      blue += p[0] == 200 && p[1] == 80 && p[2] == 20;
      green += p[0] == 40 && p[1] == 160 && p[2] == 40;
    }
  EXPECT_GT(blue + green, 100);
  char dir[] = "/tmp/fixture_robot_plot_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/run.png";
  writeRunPlot(path, in);
  const cv::Mat back = cv::imread(path);
  EXPECT_EQ(back.cols, 1500);
  EXPECT_EQ(back.rows, 1100);
  std::remove(path.c_str());
  rmdir(dir);
  EXPECT_THROW(writeRunPlot("/nonexistent-dir/run.png", in), Error);
  RunPlotInput none;
  EXPECT_THROW(drawRunPlot(none), Error);
}

}  // namespace
}  // namespace apprentice::fixture_robot
