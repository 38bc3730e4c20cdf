// `apprentice grasp quality` as a user runs it: the reference grasp's figures in JSON and text,
// the keys it prints (tests/cli/report_keys/grasp_quality.txt), and one clear error for each
// bad option and bad contacts file.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <google/protobuf/struct.pb.h>

#include "common/files.h"
#include "tests/cli/report_keys.h"
#include "tests/cli/run_cli.h"

namespace {

using apprentice::test::expectRefusedInOneLine;
using apprentice::test::runCli;

const std::string kEquator = std::string(APPRENTICE_SOURCE_DIR) + "/examples/grasp/sphere_equator_3.json";
const std::string kAntipodal = std::string(APPRENTICE_SOURCE_DIR) + "/examples/grasp/sphere_antipodal_2.json";

google::protobuf::Struct json(const std::string& args) {
  const auto r = runCli(args);
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  google::protobuf::Struct s;
  apprentice::parseJson(r.out, s, "grasp quality output");
  return s;
}

TEST(GraspQualityCli, TheEquatorGraspReproducesTheReferences) {
  const struct {
    const char* mu;
    double epsilon;
  } refs[] = {{"0.3", 0.1622}, {"0.5", 0.2759}, {"1.0", 0.5547}};
  for (const auto& ref : refs) {
    const auto s = json("grasp quality --contacts " + kEquator + " --mu " + ref.mu + " --edges 8 --json");
    EXPECT_TRUE(s.fields().at("force_closure").bool_value()) << ref.mu;
    EXPECT_NEAR(s.fields().at("epsilon").number_value(), ref.epsilon, 1e-3) << ref.mu;
    EXPECT_GT(s.fields().at("volume").number_value(), 0) << ref.mu;
  }
}

TEST(GraspQualityCli, JsonHasTheListedKeys) {
  const auto r = runCli("grasp quality --contacts " + kEquator + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto keys = apprentice::test::keyPaths(r.out);
  const auto want = apprentice::test::expectedKeyPaths("grasp_quality");
  EXPECT_EQ(keys, want) << "not printed any more:\n"
                        << apprentice::test::missingFrom(want, keys) << "not printed before:\n"
                        << apprentice::test::missingFrom(keys, want);
  for (const char* key : {"force_closure", "epsilon", "volume"}) EXPECT_TRUE(keys.count(key)) << key;
}

TEST(GraspQualityCli, DefaultsAreMuHalfAndEightEdges) {
  const auto s = json("grasp quality --contacts " + kEquator + " --json");
  EXPECT_EQ(s.fields().at("mu").number_value(), 0.5);
  EXPECT_EQ(s.fields().at("edges").number_value(), 8);
  EXPECT_NEAR(s.fields().at("epsilon").number_value(), 0.2759, 1e-3);
}

TEST(GraspQualityCli, TwoAntipodalContactsAreNotForceClosure) {
  const auto s = json("grasp quality --contacts " + kAntipodal + " --mu 1 --json");
  EXPECT_FALSE(s.fields().at("force_closure").bool_value());
  EXPECT_EQ(s.fields().at("epsilon").number_value(), 0);
  EXPECT_EQ(s.fields().at("volume").number_value(), 0);
}

TEST(GraspQualityCli, TextIsOneLine) {
  const auto r = runCli("grasp quality --contacts " + kEquator + " --mu 0.5");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << r.out;
  EXPECT_NE(r.out.find("force closure: epsilon-L1 0.2759"), std::string::npos) << r.out;
  const auto n = runCli("grasp quality --contacts " + kAntipodal);
  EXPECT_NE(n.out.find("not force closure"), std::string::npos) << n.out;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/grasp_quality_cli_" + name + ".json";
  std::ofstream(path) << text;
  return path;
}

TEST(GraspQualityCli, EachBadInputGetsOneClearError) {
  const std::string c = "grasp quality --contacts ";
  const struct {
    std::string args, names;
  } options[] = {
      {c + "/nonexistent/contacts.json", "/nonexistent/contacts.json"},
      {c + kEquator + " --mu -0.1", "--mu"},
      {c + kEquator + " --mu nan", "--mu"},
      {c + kEquator + " --mu inf", "--mu"},
      {c + kEquator + " --edges 2", "--edges"},
      {c + kEquator + " --edges -8", "--edges"},
  };
  for (const auto& o : options) expectRefusedInOneLine(o.args, o.names);

  const std::string one = R"({"position_m": [0.04, 0, 0], "normal": [-1, 0, 0]})";
  const struct {
    std::string name, text, names;
  } files[] = {
      {"bad_json", "{\"torque_radius_m\": 0.04, \"contacts\": [", "bad_json"},
      {"not_an_object", "[1, 2, 3]", "not_an_object"},
      {"unknown_key", R"({"torque_radius_m": 0.04, "contacts": [)" + one + R"(], "mu": 0.5})", "mu"},
      {"unknown_contact_key", R"({"torque_radius_m": 0.04, "contacts": [{"position_m": [0,0,0], "normal": [1,0,0], "width": 1}]})", "width"},
      {"no_contacts", R"({"torque_radius_m": 0.04, "contacts": []})", "at least one contact"},
      {"no_radius", R"({"contacts": [)" + one + "]}", "torque_radius_m"},
      {"zero_radius", R"({"torque_radius_m": 0, "contacts": [)" + one + "]}", "torque_radius_m"},
      {"negative_radius", R"({"torque_radius_m": -0.04, "contacts": [)" + one + "]}", "torque_radius_m"},
      {"zero_normal", R"({"torque_radius_m": 0.04, "contacts": [)" + one + R"(, {"position_m": [0,0,0], "normal": [0,0,0]}]})", "contacts[1].normal is zero"},
      {"nan_normal", R"({"torque_radius_m": 0.04, "contacts": [{"position_m": [0,0,0], "normal": [1,"NaN",0]}]})", "contacts[0].normal"},
      {"two_numbers", R"({"torque_radius_m": 0.04, "contacts": [{"position_m": [0,0], "normal": [1,0,0]}]})", "contacts[0].position_m"},
      {"text_number", R"({"torque_radius_m": "wide", "contacts": [)" + one + "]}", "torque_radius_m"},
  };
  for (const auto& f : files) {
    const std::string path = writeTemp(f.name, f.text);
    expectRefusedInOneLine(c + path + " --json", f.names);
    expectRefusedInOneLine(c + path, path);
  }
}

}  // namespace
