// The person's script (teach record --script) and the teaching experiment's scripts: parsing
// with clear errors, and moves that put the tape first without ever standing an object where
// another still is.
#include "host/teaching/teaching_script.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "host/task/geometry.h"
#include "host/task_robot/imitation_experiment.h"
#include "host/teaching/teaching_experiment.h"
#include "tests/common/expect_error.h"

namespace apprentice::teaching {
namespace {

using test::expectErrorIn;

const char* kScene = R"({"name": "s", "objects": [
  {"name": "box", "shape": "SHAPE_BOX", "size_m": {"x": 0.05, "y": 0.07, "z": 0.1}, "mass_kg": 0.2,
   "pose": {"position_m": {"x": -0.5, "y": -0.2, "z": 0.05}, "qw": 1}}]})";

TEST(TeachingScript, TakesAnInlineSceneOrAFileBesideTheScript) {
  const TeachingScript inline_script = scriptFromJson(
      std::string(R"({"scene": )") + kScene + R"(, "moves": [{"object": "box", "x": -0.4, "y": 0.1, "theta_deg": 30,
      "grasp": "four_finger_thumb"}]})",
      "s.json", ".");
  ASSERT_EQ(inline_script.moves.size(), 1u);
  EXPECT_EQ(inline_script.scene.objects(0).name(), "box");
  EXPECT_DOUBLE_EQ(inline_script.moves[0].theta_deg(), 30);
  EXPECT_EQ(inline_script.moves[0].grasp(), "four_finger_thumb");

  const auto dir = std::filesystem::temp_directory_path() / ("teaching_script_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene.json") << kScene;
  std::ofstream(dir / "script.json") << R"({"scene": "scene.json", "moves": [{"object": "box", "x": -0.4, "y": 0.1}]})";
  const TeachingScript from_file = loadScript((dir / "script.json").string());
  EXPECT_EQ(from_file.scene.name(), "s");
  EXPECT_EQ(from_file.moves[0].object(), "box");
  std::filesystem::remove_all(dir);
}

TEST(TeachingScript, BadScriptsAreRefusedNamingTheField) {
  const std::string scene = std::string(R"({"scene": )") + kScene;
  auto refused = [&](const std::string& text, const std::string& base, const std::string& fragment) {
    expectErrorIn([&] { scriptFromJson(text, "s.json", base); }, {"s.json", fragment});
  };
  refused(scene + R"(, "moves": []})", ".", "nothing to show");
  refused(scene + R"(, "moves": [{"object": "mug", "x": 0, "y": 0}]})", ".", "moves[0]: unknown object 'mug'");
  refused(scene + R"(, "moves": [{"object": "box", "x": "far"}]})", ".", "x");
  refused(scene + R"(, "moves": [{"object": "box", "speed": 2}]})", ".", "speed");
  refused(R"({"scene": 3, "moves": [{"object": "box"}]})", ".", "scene file's path or an inline scene");
  expectErrorIn([&] { scriptFromJson(R"({"scene": "missing.json", "moves": [{"object": "box"}]})", "s.json", "/nonexistent"); },
                {"missing.json"});
}

TEST(TeachingExperiment, ThePersonPutsTheTapeFirstAndTheOthersInVaryingOrder) {
  const auto configs = task_robot::imitationConfigurations();
  std::vector<std::vector<std::string>> orders;
  for (int start : {0, 1, 2, 3}) {
    for (int variant : {0, 1}) {
      const auto moves = teachingMoves(start, 5, "tape", variant);
      ASSERT_EQ(moves.size(), 3u);
      EXPECT_EQ(moves[0].object(), "tape");
      std::vector<std::string> order;
      for (const auto& m : moves) order.push_back(m.object());
      if (start < 3) orders.push_back(order);
      // Every move goes to the object's place in configuration 6.
      const std::vector<std::string> names = {"box", "block", "tape"};
      for (const auto& m : moves) {
        const size_t k = size_t(std::find(names.begin(), names.end(), m.object()) - names.begin());
        ASSERT_LT(k, 3u);
        EXPECT_NEAR(m.x(), configs[5].poses[k].x_m, 1e-12);
        EXPECT_NEAR(m.theta_deg(), task::radToDeg(configs[5].poses[k].theta_rad), 1e-9);
      }
    }
  }
  // Both orders of the other two occur among the demonstrations' variants.
  std::set<std::vector<std::string>> distinct(orders.begin(), orders.end());
  EXPECT_EQ(distinct.size(), 2u);
  expectErrorIn([] { teachingMoves(5, 5, "tape", 0); }, {"two different configurations"});
  expectErrorIn([] { teachingMoves(0, 5, "mug", 0); }, {"mug"});
}

}  // namespace
}  // namespace apprentice::teaching
