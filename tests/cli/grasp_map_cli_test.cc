// `apprentice grasp map train|eval` as a user runs them: a model file trained, read back and
// scored on the held-out users, the keys the reports print (tests/cli/report_keys/), and one
// clear error for each bad input.
#include <gtest/gtest.h>

#include <string>

#include <google/protobuf/struct.pb.h>

#include "common/files.h"
#include "tests/cli/report_keys.h"
#include "tests/cli/run_cli.h"

namespace {

using apprentice::test::expectRefusedInOneLine;
using apprentice::test::runCli;

google::protobuf::Struct json(const std::string& args) {
  const auto r = runCli(args);
  EXPECT_EQ(r.status, 0) << args << ": " << r.err;
  google::protobuf::Struct s;
  apprentice::parseJson(r.out, s, "grasp map output");
  return s;
}

// A quickly trained Barrett model, shared by the tests of this process.
const std::string& barrettModel() {
  static const std::string path = [] {
    const std::string p = ::testing::TempDir() + "/grasp_map_cli_barrett.pb";
    const auto r = runCli("grasp map train --hand barrett --out " + p + " --iterations 300 --json");
    EXPECT_EQ(r.status, 0) << r.err;
    return p;
  }();
  return path;
}

void expectKeys(const std::string& args, const std::string& list) {
  const auto r = runCli(args);
  ASSERT_EQ(r.status, 0) << args << ": " << r.err;
  const auto keys = apprentice::test::keyPaths(r.out);
  const auto want = apprentice::test::expectedKeyPaths(list);
  EXPECT_EQ(keys, want) << args << "\nnot printed any more:\n"
                        << apprentice::test::missingFrom(want, keys) << "not printed before:\n"
                        << apprentice::test::missingFrom(keys, want);
}

TEST(GraspMapCli, JsonHasTheListedKeys) {
  expectKeys("grasp map eval --hand barrett --model " + barrettModel() + " --json", "grasp_map_eval");
  expectKeys("grasp map train --hand barrett --out " + ::testing::TempDir() + "/keys.pb --iterations 50 --json",
             "grasp_map_train");
}

TEST(GraspMapCli, TrainWritesAModelThatEvalScoresOnTheHeldOutUsers) {
  const auto s = json("grasp map eval --hand barrett --model " + barrettModel() + " --json");
  EXPECT_EQ(s.fields().at("hand").string_value(), "barrett");
  EXPECT_EQ(s.fields().at("postures").number_value(), 570);  // users 1001..1010, 57 postures each
  const auto& users = s.fields().at("user_seeds").list_value().values();
  ASSERT_EQ(users.size(), 10);
  EXPECT_EQ(users[0].number_value(), 1001);
  EXPECT_EQ(s.fields().at("training_user_seeds").list_value().values(0).number_value(), 1);
  const double rms = s.fields().at("rms_deg").number_value();
  EXPECT_GT(rms, 0.0);
  EXPECT_LT(rms, 20.0);  // 300 epochs: trained, if not well
  EXPECT_EQ(s.fields().at("joints").list_value().values_size(), 3);  // the Barrett spread is held
  EXPECT_EQ(s.fields().at("thesis_rms_deg").number_value(), 1.47);
}

TEST(GraspMapCli, TextNamesTheFigure) {
  const auto r = runCli("grasp map eval --hand barrett --model " + barrettModel());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("barrett grasp map on 570 held-out postures of users 1001..1010: RMS joint error"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("f3_close"), std::string::npos) << r.out;
}

TEST(GraspMapCli, TheObjectSizeIsATenthInput) {
  const std::string path = ::testing::TempDir() + "/grasp_map_cli_object_size.pb";
  const auto t = runCli("grasp map train --hand barrett --out " + path + " --iterations 50 --object-size");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("(10 inputs, 16 hidden, 3 joints)"), std::string::npos) << t.out;
  const auto s = json("grasp map eval --hand barrett --model " + path + " --json");
  EXPECT_EQ(s.fields().at("postures").number_value(), 570);
  EXPECT_GT(s.fields().at("rms_deg").number_value(), 0.0);
}

TEST(GraspMapCli, EachBadInputGetsOneClearError) {
  const std::string out = ::testing::TempDir() + "/bad.pb";
  expectRefusedInOneLine("grasp map train --hand shadow --out " + out, "unknown robot hand 'shadow'");
  expectRefusedInOneLine("grasp map eval --hand shadow --model " + barrettModel(), "unknown robot hand 'shadow'");
  expectRefusedInOneLine("grasp map eval --hand dlr --model " + barrettModel(), "barrett hand, not of the dlr hand");
  expectRefusedInOneLine("grasp map eval --hand barrett --model /nonexistent/m.pb", "/nonexistent/m.pb");
  expectRefusedInOneLine("grasp map train --hand barrett --out " + out + " --seed 999", "held-out users 1001..1010");
  expectRefusedInOneLine("grasp map train --hand barrett --out " + out + " --hidden 33", "--hidden");
  expectRefusedInOneLine("grasp map train --hand barrett --out " + out + " --iterations 0", "--iterations");
  const std::string junk = ::testing::TempDir() + "/junk.pb";
  apprentice::writeFileAtomic(junk, "not a model");
  expectRefusedInOneLine("grasp map eval --hand barrett --model " + junk, junk);
}

}  // namespace
