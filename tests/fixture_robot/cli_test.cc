// `apprentice fixture record|train|run|eval` as a user meets them: one-line errors and a
// non-zero exit on bad arguments and files, and one end-to-end pass over the link with the
// simulated operator (paced apprentice-firmware): record five demonstrations, train (four
// states), run with and without the fixture (JSON keys, the plot file).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <google/protobuf/struct.pb.h>

#include "common/files.h"
#include "host/fixture/fixture_model.h"
#include "host/fixture/fixture_training.h"
#include "host/fixture/synthetic_operator.h"
#include "tests/cli/run_cli.h"

namespace {

namespace fs = std::filesystem;

std::string tempDir() {
  char dir[] = "/tmp/fixture_robot_cli_XXXXXX";
  if (!mkdtemp(dir)) return "/tmp";
  return dir;
}

using Result = apprentice::test::CliResult;
Result run(const std::string& args) { return apprentice::test::runCli(args); }

void expectOneLineError(const std::string& args, const std::string& fragment) {
  const Result r = run(args);
  EXPECT_NE(r.status, 0) << args;
  EXPECT_EQ(r.err.rfind("apprentice: error: ", 0), 0u) << args << ": " << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": " << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << args << ": '" << fragment << "' not in " << r.err;
}

std::string syntheticModel(const std::string& dir) {
  std::vector<apprentice::fixture::Demonstration> demos;
  for (int d = 0; d < 5; ++d)
    demos.push_back(apprentice::fixture::syntheticDemonstration(apprentice::fixture::narrowWorkspaceWaypoints(), {},
                                                                200 + d));
  const std::string path = dir + "/synthetic_model.pb";
  apprentice::fixture::saveFixtureModel(path, apprentice::fixture::trainFixtureModel(demos));
  return path;
}

TEST(fixture_robot_cli, BadArgumentsAndFilesGiveOneLineErrors) {
  const std::string dir = tempDir();
  const std::string model = syntheticModel(dir);
  const std::string empty = dir + "/empty";
  fs::create_directories(empty);
  const std::string bad = dir + "/bad";
  fs::create_directories(bad);
  apprentice::writeFileAtomic(bad + "/demo_1.pb", "not a recording");
  apprentice::writeFileAtomic(dir + "/afile", "x");
  apprentice::writeFileAtomic(dir + "/scenario.json", R"({"waypoints": [[0.4, 0.0, 0.1], [0.4, 0.0, 0.1]]})");

  expectOneLineError("fixture record --scenario nowhere --demos 2 --out " + dir + "/d", "nowhere");
  expectOneLineError("fixture record --scenario following --demos 0 --out " + dir + "/d", "--demos");
  expectOneLineError("fixture record --scenario following --demos 1 --out " + dir + "/d --seed -3", "--seed");
  expectOneLineError("fixture record --scenario following --demos 1 --out " + dir + "/afile", "not a directory");
  expectOneLineError("fixture record --scenario following --demos 1 --out " + dir + "/d --speedup 0", "--speedup");
  expectOneLineError("fixture record --scenario following --demos 1 --out " + dir + "/d --link tcp://127.0.0.1:1",
                     "--sim");
  expectOneLineError("fixture record --scenario " + dir + "/scenario.json --demos 1 --out " + dir + "/d",
                     "point 1");
  expectOneLineError("fixture train " + empty + " --out " + dir + "/m.pb", "no recordings");
  expectOneLineError("fixture train " + dir + "/missing --out " + dir + "/m.pb", "not a directory");
  expectOneLineError("fixture train " + bad + " --out " + dir + "/m.pb", bad + "/demo_1.pb");
  expectOneLineError("fixture run --model " + dir + "/none.pb --scenario following", "none.pb");
  expectOneLineError("fixture run --model " + bad + "/demo_1.pb --scenario following", "demo_1.pb");
  expectOneLineError("fixture run --model " + model + " --scenario following --plot " + dir + "/x.jpg", ".png");
  expectOneLineError("fixture run --model " + model + " --scenario nowhere.json", "nowhere.json");
  expectOneLineError("fixture run --model " + model + " --scenario following --sim tcp://127.0.0.1:1", "--link");
  expectOneLineError("fixture eval --seeds 0", "--seeds");
  expectOneLineError("fixture eval --workers 9", "--workers");
  expectOneLineError("fixture eval --demos 0", "--demos");
  expectOneLineError("fixture eval --experiments following,nowhere.json", "nowhere.json");
  expectOneLineError("fixture eval --experiments following,obstacle,following", "given twice");
  // Missing required arguments are CLI11's errors, also non-zero.
  EXPECT_NE(run("fixture record --demos 2 --out " + dir + "/d").status, 0);
  EXPECT_NE(run("fixture run --scenario following").status, 0);
  EXPECT_FALSE(fs::exists(dir + "/m.pb"));
  fs::remove_all(dir);
}

google::protobuf::Struct parse(const Result& r, const std::string& what) {
  google::protobuf::Struct s;
  apprentice::parseJson(r.out, s, what);
  return s;
}

TEST(fixture_robot_cli, RecordTrainRunOverTheLink) {
  const std::string dir = tempDir();
  const std::string demos = dir + "/demos";
  Result r = run("fixture record --scenario following --demos 5 --out " + demos + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto rec = parse(r, "record");
  ASSERT_EQ(rec.fields().at("demos").list_value().values_size(), 5);
  for (int n = 1; n <= 5; ++n) {
    ASSERT_TRUE(fs::exists(demos + "/demo_" + std::to_string(n) + ".pb")) << n;
    const auto& d = rec.fields().at("demos").list_value().values(n - 1).struct_value().fields();
    EXPECT_TRUE(d.at("completed").bool_value()) << n;
    EXPECT_GT(d.at("samples").number_value(), 300) << n;  // >= 50 Hz over several seconds
    EXPECT_EQ(d.at("seed").number_value(), 1000 + n);
  }

  // Trained on five demonstrations of the first experiment: four states, +y +z +x -z.
  const std::string model = dir + "/model.pb";
  r = run("fixture train " + demos + " --out " + model + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto tr = parse(r, "train");
  const auto& states = tr.fields().at("states").list_value();
  ASSERT_EQ(states.values_size(), 4) << r.out;
  int axes_found = 0;
  const double axes[4][3] = {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, -1}};
  for (const auto& a : axes) {
    for (const auto& s : states.values()) {
      const auto& d = s.struct_value().fields().at("direction").list_value();
      ASSERT_EQ(d.values_size(), 3);
      const double dot = a[0] * d.values(0).number_value() + a[1] * d.values(1).number_value() +
                         a[2] * d.values(2).number_value();
      if (dot > std::cos(20 * M_PI / 180)) {
        ++axes_found;
        break;
      }
    }
  }
  EXPECT_EQ(axes_found, 4) << r.out;
  EXPECT_TRUE(fs::exists(model));

  // One assisted run on a changed workspace given as a file (fig. 2.6's line sequence with
  // other lengths, as the built-in `changed`), and one without.
  const std::string changed = dir + "/changed.json";
  apprentice::writeFileAtomic(changed, R"({"name": "changed from a file", "waypoints": [[0.40, -0.15, 0.10],
      [0.40, 0.05, 0.10], [0.40, 0.05, 0.34], [0.70, 0.05, 0.34], [0.70, 0.05, 0.12]]})");
  const std::string plot = dir + "/run.png";
  r = run("fixture run --model " + model + " --scenario " + changed + " --seed 3 --json --plot " + plot);
  ASSERT_EQ(r.status, 0) << r.err;
  auto on = parse(r, "run");
  for (const char* key : {"rms_deviation_m", "duration_s", "states", "k", "rms_from_followed_m", "time_s"})
    EXPECT_TRUE(on.fields().count(key)) << key;
  const int n = static_cast<int>(on.fields().at("samples").number_value());
  EXPECT_GT(n, 300);
  EXPECT_EQ(on.fields().at("states").list_value().values_size(), n);
  EXPECT_EQ(on.fields().at("k").list_value().values_size(), n);
  EXPECT_EQ(on.fields().at("scenario").string_value(), "changed from a file");
  const double rms_on = on.fields().at("rms_deviation_m").number_value();
  EXPECT_GT(rms_on, 0.0);
  EXPECT_LT(rms_on, 0.05);
  EXPECT_GT(on.fields().at("duration_s").number_value(), 3.0);
  // The fixture engaged (k near xi = 0.8 somewhere) and every state is one of the model's.
  double k_max = 0;
  for (const auto& k : on.fields().at("k").list_value().values()) {
    EXPECT_GE(k.number_value(), 0.5);
    k_max = std::max(k_max, k.number_value());
  }
  EXPECT_GT(k_max, 0.7);
  for (const auto& s : on.fields().at("states").list_value().values()) {
    EXPECT_GE(s.number_value(), 0);
    EXPECT_LT(s.number_value(), 4);
  }
  EXPECT_TRUE(on.fields().at("right_states").has_bool_value());
  ASSERT_TRUE(fs::exists(plot));
  EXPECT_GT(fs::file_size(plot), 10000u);

  r = run("fixture run --model " + model + " --scenario obstacle --seed 3 --no-fixture --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto off = parse(r, "run --no-fixture");
  EXPECT_FALSE(off.fields().at("fixture").bool_value());
  EXPECT_TRUE(off.fields().at("has_detour").bool_value());
  const auto& det = off.fields().at("detour").struct_value().fields();
  EXPECT_EQ(det.at("leave_segment").number_value(), 1);
  EXPECT_EQ(det.at("return_segment").number_value(), 4);
  EXPECT_TRUE(det.at("k_drop_s").has_null_value());  // no fixture, no k drop
  EXPECT_GT(off.fields().at("rms_deviation_m").number_value(), off.fields().at("rms_from_followed_m").number_value());
  fs::remove_all(dir);
}

// The headline of chapter 2 over the link: on each of five seeds (a model per seed from five
// demonstrations, as `fixture eval`), the fixture lowers the RMS deviation from the intended
// path; the operator is given as a file (every field at its default but the glove's 1 mm,
// written out), and the operators row reports the same means.
TEST(fixture_robot_cli, TheFixtureLowersTheDeviationOnEachOfFiveSeedsOverTheLink) {
  const std::string dir = tempDir();
  const std::string person = dir + "/operator.json";
  apprentice::writeFileAtomic(person, R"({"glove_noise_m": 0.001, "adaptation_time_s": 1.5})");
  Result r = run("fixture eval --seeds 5 --experiments following --operator " + person + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto ev = parse(r, "eval");
  const auto& seeds = ev.fields().at("seeds").list_value();
  ASSERT_EQ(seeds.values_size(), 5);
  double sum_off = 0, sum_on = 0;
  for (const auto& sv : seeds.values()) {
    const auto& sf = sv.struct_value().fields();
    const auto& runs = sf.at("runs").list_value();
    ASSERT_EQ(runs.values_size(), 2) << r.out;
    double rms[2] = {0, 0};
    for (const auto& rv : runs.values()) {
      const auto& rf = rv.struct_value().fields();
      ASSERT_TRUE(rf.at("rms_deviation_m").has_number_value()) << r.out;  // a run's figures sit in the run
      rms[rf.at("fixture").bool_value() ? 1 : 0] = rf.at("rms_deviation_m").number_value();
    }
    EXPECT_GT(rms[0], 0.0);
    EXPECT_LT(rms[1], rms[0]) << "seed " << sf.at("seed").number_value();
    sum_off += rms[0];
    sum_on += rms[1];
  }
  EXPECT_LT(sum_on, 0.8 * sum_off);  // measured: about 40 % lower
  const auto& ops = ev.fields().at("operators").list_value();
  ASSERT_EQ(ops.values_size(), 1);
  const auto& op = ops.values(0).struct_value().fields();
  EXPECT_EQ(op.at("name").string_value(), person);
  EXPECT_NEAR(op.at("rms_without_m").number_value(), sum_off / 5, 1e-9);
  EXPECT_NEAR(op.at("rms_with_m").number_value(), sum_on / 5, 1e-9);
  EXPECT_NEAR(op.at("reduction").number_value(), 1 - sum_on / sum_off, 1e-9);
  EXPECT_EQ(op.at("models").number_value(), 5);
  EXPECT_EQ(op.at("options").struct_value().fields().at("glove_noise_m").number_value(), 0.001);
  for (const char* key : {"duration_ratio", "states_found", "four_state_models", "raised", "paths"})
    EXPECT_TRUE(op.count(key)) << key;

  // A bad operator file is refused with its reason before anything runs.
  apprentice::writeFileAtomic(person, R"({"glove_noise": 0.001})");
  r = run("fixture eval --seeds 1 --operator " + person);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("glove_noise"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
