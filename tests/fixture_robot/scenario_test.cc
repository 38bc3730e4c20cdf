// Scenario files and built-ins (host/fixture/scenario.h): the three experiments, the file
// format, and every validation error naming the file and the point.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "common/error.h"
#include "host/fixture/scenario.h"
#include "host/fixture/synthetic_operator.h"

namespace apprentice::fixture {
namespace {

// Expects parseScenarioJson(text) to throw an Error whose message has every fragment.
void expectError(const std::string& text, std::initializer_list<const char*> fragments,
                 const WorkspaceBox& ws = {}) {
  try {
    parseScenarioJson(text, "s.json", ws);
    ADD_FAILURE() << "no error for " << text;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("s.json", 0), 0u) << m;
    for (const char* f : fragments) EXPECT_NE(m.find(f), std::string::npos) << "'" << f << "' not in: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(fixture_robot_scenario, BuiltinsAreTheThreeExperiments) {
  EXPECT_EQ(builtinScenarioNames(), (std::vector<std::string>{"following", "changed", "obstacle"}));
  const Scenario f = builtinScenario("following");
  EXPECT_EQ(f.waypoints_m, narrowWorkspaceWaypoints());
  EXPECT_FALSE(f.hasDetour());
  EXPECT_EQ(&f.followedPath(), &f.waypoints_m);
  const Scenario c = builtinScenario("changed");
  EXPECT_EQ(c.waypoints_m, changedWorkspaceWaypoints());
  EXPECT_FALSE(c.hasDetour());
  const Scenario o = builtinScenario("obstacle");
  EXPECT_EQ(o.waypoints_m, narrowWorkspaceWaypoints());
  ASSERT_EQ(o.detour_m.size(), 9u);
  EXPECT_EQ(&o.followedPath(), &o.detour_m);
  // The lift over the box on the first +y line, then the trained path.
  EXPECT_TRUE(o.detour_m[2].isApprox(Eigen::Vector3d(0.40, -0.10, 0.18)));
  EXPECT_TRUE(o.detour_m[3].isApprox(Eigen::Vector3d(0.40, 0.00, 0.18)));
  EXPECT_TRUE(o.detour_m.front().isApprox(o.waypoints_m.front()));
  EXPECT_TRUE(o.detour_m.back().isApprox(o.waypoints_m.back()));
  for (const auto& n : builtinScenarioNames()) EXPECT_NO_THROW(validateScenario(builtinScenario(n), n));
  EXPECT_THROW(builtinScenario("narrow"), Error);
  EXPECT_FALSE(isBuiltinScenario("Following"));
}

TEST(fixture_robot_scenario, ParsesAFileWithDetourAndName) {
  const Scenario s = parseScenarioJson(
      R"({"name": "box", "waypoints": [[0.4, -0.2, 0.1], [0.4, 0.1, 0.1]],
          "detour": [[0.4, -0.2, 0.1], [0.4, -0.2, 0.2], [0.4, 0.1, 0.2], [0.4, 0.1, 0.1]]})",
      "s.json");
  EXPECT_EQ(s.name, "box");
  ASSERT_EQ(s.waypoints_m.size(), 2u);
  EXPECT_TRUE(s.waypoints_m[1].isApprox(Eigen::Vector3d(0.4, 0.1, 0.1)));
  ASSERT_EQ(s.detour_m.size(), 4u);
  EXPECT_TRUE(s.detour_m[2].isApprox(Eigen::Vector3d(0.4, 0.1, 0.2)));
  // Without a name the file names it; integers are numbers too.
  const Scenario t = parseScenarioJson(R"({"waypoints": [[0, 0.5, 1], [0.5, 0.5, 1]]})", "t.json");
  EXPECT_EQ(t.name, "t.json");
  EXPECT_FALSE(t.hasDetour());
  // The file format round-trips.
  const Scenario o = builtinScenario("obstacle");
  const Scenario r = parseScenarioJson(scenarioToJson(o), "round trip");
  EXPECT_EQ(r.name, "obstacle");
  EXPECT_EQ(r.waypoints_m, o.waypoints_m);
  EXPECT_EQ(r.detour_m, o.detour_m);
}

TEST(fixture_robot_scenario, EveryErrorNamesTheFileAndThePoint) {
  expectError("not json", {});
  expectError("[[0, 0, 0.1], [0, 1, 0.1]]", {});  // root must be an object
  expectError(R"({"detour": [[0, 0, 0.1], [0, 0.1, 0.1]]})", {"no \"waypoints\""});
  expectError(R"({"waypoints": 3})", {"\"waypoints\"", "array", "a number"});
  expectError(R"({"waypoints": [[0, 0, 0.1], 7]})", {"\"waypoints\" point 1", "a number"});
  expectError(R"({"waypoints": [[0, 0, 0.1], [0, 1]]})", {"\"waypoints\" point 1", "2 values", "exactly 3"});
  expectError(R"({"waypoints": [[0, 0, 0.1], [0, 0.1, 0.1, 4]]})", {"point 1", "4 values"});
  expectError(R"({"waypoints": [[0, "a", 0.1], [0, 0.1, 0.1]]})", {"point 0", "coordinate 1", "a string"});
  expectError(R"({"waypoints": [[0, null, 0.1], [0, 0.1, 0.1]]})", {"point 0", "coordinate 1", "null"});
  expectError(R"({"waypoints": [[0, 0, 0.1]]})", {"\"waypoints\"", "1 point", "at least 2"});
  expectError(R"({"waypoints": []})", {"0 point", "at least 2"});
  expectError(R"({"waypoints": [[0, 0, 0.1], [0, 0.1, 0.1], [0, 0.1, 0.1]]})",
              {"\"waypoints\" point 2", "repeats point 1"});
  expectError(R"({"waypoints": [[0, 0, 0.1], [0, 0.1, 1e999]]})", {"range"});  // the JSON parser's
  try {
    validateScenarioPath({{0, 0, 0.1}, {0, NAN, 0.1}}, "s.json", "detour");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: \"detour\" point 1 is not finite"), std::string::npos) << e.what();
  }
  expectError(R"({"waypoints": [[0, 0, 0.1], [2.0, 0.1, 0.1]]})", {"\"waypoints\" point 1", "(2, 0.1, 0.1)", "workspace"});
  expectError(R"({"waypoints": [[0, 0, -0.1], [0, 0.1, 0.1]]})", {"point 0", "workspace"});
  expectError(R"({"waypoints": [[0, 0, 0.1], [0, 0.1, 0.1]], "detour": [[0, 0, 0.1], [0, 0, 0.1]]})",
              {"\"detour\" point 1", "repeats"});
  expectError(R"({"waypoints": [[0, 0, 0.1], [0, 0.1, 0.1]], "detour": [[0, 0, 0.1], [0, 0, 1.5]]})",
              {"\"detour\" point 1", "workspace"});
  expectError(R"({"waypoints": [[0, 0, 0.1], [0, 0.1, 0.1]], "detour": []})", {"\"detour\" is empty"});
  expectError(R"({"waypoints": [[0, 0, 0.1], [0, 0.1, 0.1]], "detour": [[0, 0, 0.1]]})", {"\"detour\"", "1 point"});
  expectError(R"({"waypoint": [[0, 0, 0.1], [0, 0.1, 0.1]]})", {"unknown key \"waypoint\""});
  expectError(R"({"waypoints": [[0, 0, 0.1], [0, 0.1, 0.1]], "name": 5})", {"\"name\"", "string"});
  // A smaller workspace (the firmware's ws.* parameters) refuses what the default takes.
  WorkspaceBox small;
  small.max_m = Eigen::Vector3d(0.5, 0.5, 0.5);
  expectError(R"({"waypoints": [[0, 0, 0.1], [0.6, 0, 0.1]]})", {"point 1", "workspace"}, small);
  EXPECT_THROW(validateScenario(builtinScenario("changed"), "changed", small), Error);  // x = 0.70
}

TEST(fixture_robot_scenario, ResolvesBuiltinNamesAndFiles) {
  EXPECT_EQ(resolveScenario("obstacle").detour_m.size(), 9u);
  char dir[] = "/tmp/fixture_robot_scenario_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/mine.json";
  {
    std::ofstream f(path);
    f << R"({"waypoints": [[0.4, -0.15, 0.1], [0.4, 0.05, 0.1], [0.4, 0.05, 0.38]]})";
  }
  const Scenario s = resolveScenario(path);
  EXPECT_EQ(s.waypoints_m.size(), 3u);
  EXPECT_EQ(s.name, path);
  try {
    resolveScenario(std::string(dir) + "/missing.json");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("following, changed, obstacle"), std::string::npos) << e.what();
  }
  {
    std::ofstream f(path);
    f << R"({"waypoints": [[0.4, -0.15, 0.1]]})";
  }
  try {
    resolveScenario(path);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
  }
  EXPECT_THROW(resolveScenario(""), Error);
  EXPECT_THROW(resolveScenario(dir), Error);  // a directory is not a scenario file
  std::remove(path.c_str());
  rmdir(dir);
}

}  // namespace
}  // namespace apprentice::fixture
