// teach record, learn, show, imitate and eval as a user runs them: bad input refused with one
// clear error before anything is written, and a task learned from recording folders.
#include <filesystem>
#include <fstream>

#include <google/protobuf/struct.pb.h>
#include <gtest/gtest.h>

#include "common/files.h"
#include "proto/task.pb.h"
#include "tests/cli/run_cli.h"

namespace apprentice {
namespace {

namespace fs = std::filesystem;
using test::runCli;

std::string tempBase(const std::string& what) {
  return ::testing::TempDir() + "/apprentice_" + what + "_" + std::to_string(::getpid());
}

TEST(CliTeach, BadInputIsRefusedWithOneErrorAndNothingWritten) {
  const std::string base = tempBase("teach_bad");
  fs::remove_all(base);
  fs::create_directories(base);
  const std::string scene = std::string(APPRENTICE_SOURCE_DIR) + "/examples/teaching/demo_scene.json";
  std::ofstream(base + "/unknown.json") << R"({"scene": ")" << scene
                                        << R"(", "moves": [{"object": "mug", "x": -0.4, "y": 0.1}]})";
  std::ofstream(base + "/unreachable.json") << R"({"scene": ")" << scene
                                            << R"(", "moves": [{"object": "box", "x": -3.0, "y": 0.1}]})";
  std::ofstream(base + "/not_an_image.png") << "not an image";
  const std::string out = base + "/recording";
  struct Case {
    std::string args, fragment;
  };
  const Case cases[] = {
      {"teach record --script " + base + "/unknown.json --out " + out, "unknown object 'mug'"},
      {"teach record --speedup 0 --script " + base + "/unreachable.json --out " + out, "off the table"},
      {"teach record --script /nonexistent/s.json --out " + out, "/nonexistent/s.json"},
      {"teach imitate --goal-image /nonexistent/goal.png", "cannot read the goal image"},
      {"teach imitate --goal-image " + base + "/not_an_image.png", "cannot read the goal image"},
      {"teach imitate --goal-image " + base + "/not_an_image.png --models /nonexistent/models", "--models"},
      {"teach learn /nonexistent/recording --out " + base + "/task.json", "no observations.json"},
      {"teach show /nonexistent/task.json", "/nonexistent/task.json"},
      {"teach eval --starts 6", "--starts"},
      {"teach eval --run-from 0", "--run-from"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = runCli(c.args);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(base + "/task.json"));
  // An existing recording folder is never overwritten.
  fs::create_directories(out);
  const auto r = runCli("teach record --script " + base + "/unknown.json --out " + out);
  EXPECT_NE(r.err.find("exists"), std::string::npos) << r.err;
  fs::remove_all(base);
}

// Table 5.5's three demonstrations as three recording folders: teach learn gives Tables 5.6
// and 5.7 and their constraints; advice adds one; teach show prints them back.
TEST(CliTeach, LearnAndShowATaskFromRecordingFolders) {
  const std::string base = tempBase("teach_learn");
  fs::remove_all(base);
  task::DemonstrationSet table;
  readJsonFile(std::string(APPRENTICE_SOURCE_DIR) + "/examples/task/demonstrations_table_5_5.json", table);
  std::string dirs;
  for (int d = 0; d < table.demonstrations_size(); ++d) {
    const std::string dir = base + "/demo" + std::to_string(d + 1);
    fs::create_directories(dir);
    task::DemonstrationSet one;
    *one.add_demonstrations() = table.demonstrations(d);
    writeJsonFile(dir + "/observations.json", one);
    dirs += " " + dir;
  }
  const auto learned = runCli("teach learn" + dirs + " --out " + base + "/task.json --advice \"box before block\" --json");
  ASSERT_EQ(learned.status, 0) << learned.err;
  google::protobuf::Struct doc;
  parseJson(learned.out, doc, "teach learn output");
  EXPECT_EQ(doc.fields().at("states").list_value().values_size(), 5);
  const auto& cons = doc.fields().at("constraints").list_value();
  ASSERT_EQ(cons.values_size(), 4);  // C<D, C<E, D<E learned; E<D advised
  EXPECT_EQ(cons.values(3).list_value().values(0).string_value(), "E");
  EXPECT_EQ(doc.fields().at("advice").list_value().values(0).string_value(), "box before block");
  const auto shown = runCli("teach show " + base + "/task.json");
  ASSERT_EQ(shown.status, 0) << shown.err;
  EXPECT_NE(shown.out.find("sequence 3: B-C-D-E"), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("constraints (4): C<D C<E D<E E<D"), std::string::npos) << shown.out;
  fs::remove_all(base);
}

}  // namespace
}  // namespace apprentice
