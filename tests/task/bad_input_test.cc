// Bad input is refused with a message naming the problem; nothing crashes.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "common/error.h"
#include "common/files.h"
#include "host/task/task_planning.h"
#include "proto/task.pb.h"

namespace apprentice::task {
namespace {
using ::testing::HasSubstr;

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kScene = R"({
  "workspace": {"x_min_m": -0.2, "x_max_m": 0.2, "y_min_m": -0.1, "y_max_m": 0.1,
                "base_x_m": 0, "base_y_m": -0.5, "reach_min_m": 0.2, "reach_max_m": 0.8,
                "wrist_yaw_limit_deg": 180},
  "object_types": [{"name": "cube", "size_x_m": 0.04, "size_y_m": 0.04, "height_m": 0.05,
                    "grasps": [{"name": "cube_top", "spheres": [{"z_m": 0.1, "radius_m": 0.02}]}]}],
  "objects": [{"name": "a", "type": "cube", "x": 0, "y": 0, "theta_deg": 0,
               "target": {"x": 0.1, "y": 0, "theta_deg": 0}}]
})";

Scene sceneFrom(const std::string& json) {
  SceneSpec spec;
  parseJson(json, spec, "scene.json");
  return sceneFromSpec(spec, "scene.json");
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("test bug: " + from);
  return s.replace(at, from.size(), to);
}

TEST(TaskBadInput, SceneFieldsAreChecked) {
  EXPECT_NO_THROW(sceneFrom(kScene));
  EXPECT_THAT(errorOf([] { sceneFrom(replaced(kScene, "\"type\": \"cube\"", "\"type\": \"ball\"")); }),
              HasSubstr("unknown type 'ball'"));
  EXPECT_THAT(errorOf([] { sceneFrom(replaced(kScene, "\"x\": 0,", "\"x\": \"NaN\",")); }),
              HasSubstr("objects[0].x is not a finite number"));
  EXPECT_THAT(errorOf([] { sceneFrom(replaced(kScene, "\"height_m\": 0.05", "\"height_m\": -1")); }),
              HasSubstr("height_m must be positive"));
  EXPECT_THAT(errorOf([] { sceneFrom(replaced(kScene, "\"reach_max_m\": 0.8", "\"reach_max_m\": 0.1")); }),
              HasSubstr("reach_min_m < reach_max_m"));
  EXPECT_THAT(errorOf([] { sceneFrom(replaced(kScene, "\"radius_m\": 0.02", "\"radius_m\": 0")); }),
              HasSubstr("spheres[0].radius_m must be positive"));
  EXPECT_THAT(errorOf([] { sceneFrom(replaced(kScene, "\"objects\": [", "\"objects\": [], \"x\": [")); }),
              HasSubstr("scene.json"));  // unknown field refused by the parser
  EXPECT_THAT(errorOf([] { sceneFrom("{\"workspace\": {}}"); }), HasSubstr("workspace"));
  EXPECT_THAT(errorOf([] { sceneFrom(replaced(kScene, "\"x\": 0,", "\"x\": 1e300,")); }),
              HasSubstr("more than 100 m"));
  EXPECT_THAT(errorOf([] {
                sceneFrom(replaced(kScene, "\"objects\": [",
                                   "\"free_space\": {\"grid_m\": 0.0001, \"angle_step_deg\": 1}, \"objects\": ["));
              }),
              HasSubstr("too fine"));
  EXPECT_THAT(errorOf([] { sceneFrom("not json"); }), HasSubstr("scene.json"));
  EXPECT_THAT(errorOf([] { loadScene("/nonexistent/scene.json"); }), HasSubstr("/nonexistent/scene.json"));
  // Two objects of one name, two grasps of one name.
  EXPECT_THAT(errorOf([] {
                sceneFrom(replaced(kScene, "\"objects\": [",
                                   "\"objects\": [{\"name\": \"a\", \"type\": \"cube\"},"));
              }),
              HasSubstr("duplicate object 'a'"));
  EXPECT_THAT(errorOf([] {
                sceneFrom(replaced(kScene, "\"grasps\": [",
                                   "\"grasps\": [{\"name\": \"cube_top\"},"));
              }),
              HasSubstr("grasp name 'cube_top' is used twice"));
}

TEST(TaskBadInput, AdviceNamesTheObjectOrClause) {
  const Scene s = sceneFrom(kScene);
  EXPECT_THAT(errorOf([&] { parseAdvice(s, "plate first"); }), HasSubstr("unknown object 'plate'"));
  EXPECT_THAT(errorOf([&] { parseAdvice(s, "a after b"); }), HasSubstr("not understood"));
  EXPECT_THAT(errorOf([&] { parseAdvice(s, "a before a"); }), HasSubstr("before itself"));
  EXPECT_THAT(errorOf([&] { parseAdvice(s, " ; "); }), HasSubstr("empty"));
}

TEST(TaskBadInput, DemonstrationsAreChecked) {
  auto learnFrom = [](const std::string& json) {
    DemonstrationSet spec;
    parseJson(json, spec, "demos.json");
    return learnTask(demonstrationsFromSpec(spec, "demos.json"));
  };
  EXPECT_THAT(errorOf([&] { learnFrom("{}"); }), HasSubstr("no demonstrations"));
  EXPECT_THAT(errorOf([&] { learnFrom(R"({"demonstrations": [{"moves": []}]})"); }),
              HasSubstr("demonstrations[0] has no moves"));
  EXPECT_THAT(errorOf([&] {
                learnFrom(R"({"demonstrations": [{"moves": [{"object": "box", "x": "NaN"}]}]})");
              }),
              HasSubstr("moves[0].x is not a finite number"));
  EXPECT_THAT(errorOf([&] {
                learnFrom(R"({"demonstrations": [{"moves": [{"object": "", "x": 1}]}]})");
              }),
              HasSubstr("object is empty"));
  EXPECT_THAT(errorOf([&] {
                learnFrom(R"({"demonstrations": [{"moves": [{"object": "a", "theta": 1}]}]})");
              }),
              HasSubstr("demos.json"));
  EXPECT_THAT(errorOf([] { generateStates({}); }), HasSubstr("no demonstrations"));
  EXPECT_THAT(errorOf([&] {
                learnFrom(R"({"demonstrations": [{"moves": [{"object": "a", "x": 2e9}]}]})");
              }),
              HasSubstr("more than 100 m"));
}

TEST(TaskBadInput, TaskFilesAndSequencesAreChecked) {
  auto task = [](const std::string& json) {
    google::protobuf::Struct doc;
    parseJson(json, doc, "task.json");
    return taskFromJson(doc, "task.json");
  };
  const std::string ok = R"({"states": [{"id": "A", "object": "a", "position_relative_to": null,
      "orientation_relative_to": null, "x": 0.1, "y": 0, "theta_deg": 0}],
      "sequences": [["A"]], "constraints": [], "goal": ["A"]})";
  EXPECT_NO_THROW(task(ok));
  EXPECT_THAT(errorOf([&] { task(replaced(ok, "\"goal\": [\"A\"]", "\"goal\": [\"Q\"]")); }),
              HasSubstr("unknown state 'Q'"));
  EXPECT_THAT(errorOf([&] { task(replaced(ok, "\"x\": 0.1", "\"x\": \"far\"")); }),
              HasSubstr("states[0].x must be a number"));
  EXPECT_THAT(errorOf([&] { task(replaced(ok, "\"constraints\": []", "\"constraints\": [[\"A\"]]")); }),
              HasSubstr("[before_id, after_id]"));
  EXPECT_THAT(errorOf([&] { task(replaced(ok, "\"position_relative_to\": null", "\"position_relative_to\": \"a\"")); }),
              HasSubstr("relative to its own object"));
  // A task about an object the scene does not have.
  Scene s = sceneFrom(kScene);
  EXPECT_THAT(errorOf([&] { applyTask(s, task(replaced(ok, "\"object\": \"a\"", "\"object\": \"mug\""))); }),
              HasSubstr("unknown object 'mug'"));
  // Sequences: a state label used for two objects.
  google::protobuf::Struct doc;
  parseJson(R"({"sequences": [[{"state": "A", "object": "a"}], [{"state": "A", "object": "b"}]]})", doc, "s");
  EXPECT_THAT(errorOf([&] { generalizeTask(labelledSequencesFromJson(doc, "s")); }),
              HasSubstr("state 'A' is about both 'a' and 'b'"));
  parseJson(R"({"sequences": [[{"state": "A"}]]})", doc, "s");
  EXPECT_THAT(errorOf([&] { labelledSequencesFromJson(doc, "s"); }), HasSubstr("missing \"object\""));
  parseJson(R"({"sequences": []})", doc, "s");
  EXPECT_THAT(errorOf([&] { labelledSequencesFromJson(doc, "s"); }), HasSubstr("empty"));
}

}  // namespace
}  // namespace apprentice::task

namespace apprentice::task {
namespace {

TEST(TaskBadInput, PlanFilesNameUnknownOpsObjectsLocationsAndGrasps) {
  SceneSpec spec;
  parseJson(kScene, spec, "scene.json");
  const PlanningProblem p(sceneFromSpec(spec, "scene.json"), {});
  auto steps = [&](const std::string& json) {
    google::protobuf::Struct doc;
    parseJson(json, doc, "plan.json");
    return planStepsFromJson(p, doc, "plan.json");
  };
  const std::string ok = R"({"plan": [
      {"op": "pickUp", "object": "a", "location": "loc_a_s", "grasp": "cube_top"},
      {"op": "putDown", "object": "a", "location": "loc_a_t", "grasp": "cube_top"}]})";
  const auto good = steps(ok);
  ASSERT_EQ(good.size(), 2u);
  EXPECT_TRUE(validatePlan(p, good).valid);
  EXPECT_THAT(errorOf([&] { steps(replaced(ok, "\"grasp\": \"cube_top\"", "\"grasp\": \"pinch\"")); }),
              HasSubstr("plan[0]: unknown grasp 'pinch' for object 'a'"));
  EXPECT_THAT(errorOf([&] { steps(replaced(ok, "\"op\": \"pickUp\"", "\"op\": \"grab\"")); }),
              HasSubstr("unknown op 'grab'"));
  EXPECT_THAT(errorOf([&] { steps(replaced(ok, "\"loc_a_t\"", "\"loc_z\"")); }),
              HasSubstr("plan[1]: unknown location 'loc_z'"));
  EXPECT_THAT(errorOf([&] { steps(replaced(ok, "\"object\": \"a\"", "\"object\": \"zz\"")); }),
              HasSubstr("unknown object 'zz'"));
  EXPECT_THAT(errorOf([&] { steps("{\"plan\": 3}"); }), HasSubstr("must be an array"));
}

}  // namespace
}  // namespace apprentice::task
