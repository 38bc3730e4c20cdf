// The thesis's own results (sections 5.5.1, 5.5.3, 5.5.4): Tables 5.4 to 5.7 and the two
// planning examples, from the example files shipped in examples/task/.
#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/files.h"
#include "host/task/task_planning.h"
#include "proto/task.pb.h"

namespace apprentice::task {
namespace {

std::string example(const std::string& name) {
  return std::string(APPRENTICE_SOURCE_DIR) + "/examples/task/" + name;
}

TaskModel learnTable5_5() {
  DemonstrationSet spec;
  readJsonFile(example("demonstrations_table_5_5.json"), spec);
  return learnTask(demonstrationsFromSpec(spec, "table 5.5"));
}

TEST(TaskThesis, Table5_6StatesFromTable5_5Observations) {
  const TaskModel t = learnTable5_5();
  struct Row { const char* id; const char* object; const char* pos; const char* ori; int x_mm, y_mm, theta_deg; };
  // Table 5.6 (x, z, theta) in mm and degrees; relative entries are world-frame offsets.
  const Row table[] = {{"A", "box", "", "", 217, -50, -3},
                       {"B", "block", "", "", 268, -82, -138},
                       {"C", "tape", "", "", 16, -63, 54},
                       {"D", "block", "tape", "tape", -124, 37, -91},
                       {"E", "box", "block", "block", -17, 88, -86}};
  ASSERT_EQ(t.states.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    const GeneratedState& s = t.states[k];
    SCOPED_TRACE(s.id);
    EXPECT_EQ(s.id, table[k].id);
    EXPECT_EQ(s.object, table[k].object);
    EXPECT_EQ(s.position_relative_to.value_or(""), table[k].pos);
    EXPECT_EQ(s.orientation_relative_to.value_or(""), table[k].ori);
    EXPECT_EQ(std::lround(s.x_m * 1000), table[k].x_mm);
    EXPECT_EQ(std::lround(s.y_m * 1000), table[k].y_mm);
    EXPECT_EQ(std::lround(s.theta_deg), table[k].theta_deg);
  }
}

TEST(TaskThesis, Table5_7SequencesAndTheirThreeConstraints) {
  const TaskModel t = learnTable5_5();
  const std::vector<std::vector<std::string>> seqs = {
      {"A", "C", "D", "E"}, {"A", "C", "D", "E"}, {"B", "C", "D", "E"}};
  EXPECT_EQ(t.sequences, seqs);
  EXPECT_EQ(t.constraints, (std::vector<Constraint>{{"C", "D"}, {"C", "E"}, {"D", "E"}}));
  EXPECT_EQ(t.goal, (std::vector<std::string>{"C", "D", "E"}));
}

// Advice (5.3.4) on a learned task becomes constraints between goal states: Table 5.6's goal
// is C (tape), D (block), E (box), and C<D, C<E, D<E are already learned, so "box before
// block" adds E<D (the planner then refuses the cycle) and "tape first" adds nothing.
TEST(TaskThesis, AdviceBecomesConstraintsBetweenGoalStates) {
  TaskModel t = learnTable5_5();
  EXPECT_TRUE(adviceConstraints(t, "tape first").empty());
  EXPECT_EQ(adviceConstraints(t, "box before block"), (std::vector<Constraint>{{"E", "D"}}));
  t.constraints.clear();
  const auto both = adviceConstraints(t, "tape first; box before block");
  EXPECT_EQ(std::set<Constraint>(both.begin(), both.end()), (std::set<Constraint>{{"C", "D"}, {"C", "E"}, {"E", "D"}}));
  EXPECT_EQ(both.size(), 3u);
  EXPECT_THROW(adviceConstraints(t, "mug first"), Error);
  EXPECT_THROW(adviceConstraints(t, "tape, then the box"), Error);
  EXPECT_THROW(adviceConstraints(t, "box before box"), Error);
}

TEST(TaskThesis, Table5_4SequencesGiveThirtyTwoConstraints) {
  google::protobuf::Struct doc;
  readJsonStruct(example("sequences_table_5_4.json"), doc);
  const Generalization g = generalizeTask(labelledSequencesFromJson(doc, "table 5.4"));
  EXPECT_EQ(g.constraints.size(), 32u);
  // Each of the 32 appears in every demonstration where both states occur, in this order.
  const std::set<Constraint> got(g.constraints.begin(), g.constraints.end());
  for (const Constraint& c : std::vector<Constraint>{{"A", "J"}, {"B", "D"}, {"E", "H"}, {"H", "F"},
                                                     {"I", "J"}, {"J", "G"}, {"C", "F"}})
    EXPECT_TRUE(got.count(c)) << c.first << "<" << c.second;
  // B/C, D/E, D/F, E/F were demonstrated both ways and are gone.
  const std::vector<Constraint> contra = {{"B", "C"}, {"D", "E"}, {"D", "F"}, {"E", "F"}};
  EXPECT_EQ(g.contradictions, contra);
  EXPECT_EQ(g.goal.size(), 10u);
}

TEST(TaskThesis, Section5_5_1PlanStoresTheTapeInAFreeLocation) {
  const Scene scene = loadScene(example("scene_5_5_1.json"));
  const TaskPlan tp = planTask(scene, {}, SearchOptions{});
  ASSERT_TRUE(tp.result.found) << tp.reason;
  const PlanningProblem& p = *tp.problem;
  ASSERT_EQ(tp.result.steps.size(), 8u);  // as in the thesis
  EXPECT_TRUE(validatePlan(p, tp.result.steps).valid);
  int tape_free = 0, others_free = 0;
  for (const PlanStep& s : tp.result.steps)
    if (s.op == Op::kPutDown && p.locations()[s.location].kind == LocationKind::kFree)
      (scene.objects[s.object].name == "tape" ? tape_free : others_free)++;
  EXPECT_EQ(tape_free, 1);
  EXPECT_EQ(others_free, 0);
  // Breadth-first search agrees that 8 is the shortest.
  SearchOptions bfs;
  bfs.method = SearchMethod::kBreadthFirst;
  EXPECT_EQ(planTask(scene, {}, bfs).result.steps.size(), 8u);
}

void expectTapeFirstPlan(const Scene& scene, const TaskPlan& tp) {
  ASSERT_TRUE(tp.result.found) << tp.reason;
  const PlanningProblem& p = *tp.problem;
  ASSERT_EQ(tp.result.steps.size(), 10u);  // the longer plan of section 5.5.3
  EXPECT_TRUE(validatePlan(p, tp.result.steps).valid);
  int tape_at_target = -1;
  for (size_t i = 0; i < tp.result.steps.size(); ++i) {
    const PlanStep& s = tp.result.steps[i];
    if (s.op != Op::kPutDown || p.locations()[s.location].kind != LocationKind::kTarget) continue;
    if (scene.objects[s.object].name == "tape") tape_at_target = static_cast<int>(i);
    else EXPECT_GT(static_cast<int>(i), tape_at_target) << "placed before the tape";
  }
  EXPECT_EQ(tape_at_target, 5);  // box and block go to free locations first
}

TEST(TaskThesis, Section5_5_3TapeFirstGivesTheLongerPlan) {
  const Scene scene = loadScene(example("scene_5_5_3.json"));
  const TaskPlan plain = planTask(scene, {}, SearchOptions{});
  ASSERT_TRUE(plain.result.found);
  EXPECT_EQ(plain.result.steps.size(), 8u);
  const auto advice = parseAdvice(scene, "tape first");
  EXPECT_EQ(advice.size(), 2u);  // "adds two constraints"
  const TaskPlan tp = planTask(scene, advice, SearchOptions{});
  EXPECT_EQ(tp.problem->constraints().size(), 2u);
  expectTapeFirstPlan(scene, tp);
}

TEST(TaskThesis, Section5_5_4_2LearnedTaskPlansLikeSection5_5_3) {
  Scene scene = loadScene(example("scene_5_5_3.json"));
  const auto orders = applyTask(scene, learnTable5_5());
  EXPECT_EQ(orders.size(), 3u);  // C<D, C<E, D<E
  // Targets: C absolute, D from C, E from D (world-frame offsets).
  const Pose2& block = *scene.objects[scene.findObject("block")].target;
  const Pose2& tape = *scene.objects[scene.findObject("tape")].target;
  EXPECT_NEAR(block.x_m - tape.x_m, -0.371 / 3, 1e-9);
  EXPECT_NEAR(radToDeg(wrapAngle_rad(block.theta_rad - tape.theta_rad)), -91, 1e-9);
  expectTapeFirstPlan(scene, planTask(scene, orders, SearchOptions{}));
}

}  // namespace
}  // namespace apprentice::task

namespace apprentice::task {
namespace {

// Random three-object configurations of the thesis objects: A* (auto) must be as short as
// breadth-first search, and both must agree on whether there is a plan.
TEST(TaskThesis, RandomConfigurationsOfTheThreeObjectsPlanShortest) {
  const Scene base = loadScene(example("scene_5_5_3.json"));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-0.20, 0.26), uy(-0.10, 0.10), ut(-180, 180);
  auto randomPose = [&] { return Pose2{ux(rng), uy(rng), degToRad(ut(rng))}; };
  int planned = 0;
  for (int trial = 0; trial < 80; ++trial) {
    Scene s = base;
    for (SceneObject& o : s.objects) {
      o.pose = randomPose();
      o.target = randomPose();
    }
    SearchOptions bfs;
    bfs.method = SearchMethod::kBreadthFirst;
    const TaskPlan a = planTask(s, {}, SearchOptions{});
    const TaskPlan b = planTask(s, {}, bfs);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + a.reason);
    ASSERT_EQ(a.result.found, b.result.found);
    if (!a.result.found) continue;
    ++planned;
    EXPECT_EQ(a.result.steps.size(), b.result.steps.size());
    EXPECT_TRUE(validatePlan(*a.problem, a.result.steps).valid);
  }
  EXPECT_GE(planned, 8);  // the sample must exercise the planner, not only the checks
}

}  // namespace
}  // namespace apprentice::task
