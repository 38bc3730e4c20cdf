// The operators, the searches (shortest plans, packed states) and the plan validator.
#include "host/task/planner.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "host/task/bench.h"
#include "host/task/task_planning.h"
#include "tests/task/test_scenes.h"

namespace apprentice::task {
namespace {
using namespace testing;  // the shared test scenes

SearchOptions with(SearchMethod m) {
  SearchOptions o;
  o.method = m;
  return o;
}

TEST(TaskPlanner, AStarIsShortestOnEveryNarrowInstanceUpToSixObjects) {
  for (int n = 1; n <= 6; ++n)
    for (uint32_t seed = 1; seed <= 4; ++seed) {
      SCOPED_TRACE("n=" + std::to_string(n) + " seed=" + std::to_string(seed));
      const PlanningProblem p(narrowWorkspaceScene(n, seed), {});
      const PlanResult r = plan(p, with(SearchMethod::kAStar));
      ASSERT_TRUE(r.found) << r.reason;
      EXPECT_EQ(static_cast<int>(r.steps.size()), narrowWorkspaceOptimalLength(n, seed));
      EXPECT_TRUE(validatePlan(p, r.steps).valid) << validatePlan(p, r.steps).reason;
      EXPECT_LE(initialHeuristic(p), static_cast<int>(r.steps.size()));  // admissible
      // The default search is A* at this size.
      EXPECT_EQ(plan(p, SearchOptions{}).method, SearchMethod::kAStar);
    }
}

TEST(TaskPlanner, BreadthFirstAgreesWithAStarOnLength) {
  for (int n = 2; n <= 4; ++n) {
    ASSERT_GT(narrowWorkspaceOptimalLength(n, 3), 0) << "seed 3 must displace something";
    const PlanningProblem p(narrowWorkspaceScene(n, 3), {});
    const PlanResult a = plan(p, with(SearchMethod::kAStar));
    const PlanResult b = plan(p, with(SearchMethod::kBreadthFirst));
    ASSERT_TRUE(a.found && b.found);
    EXPECT_EQ(a.steps.size(), b.steps.size());
    EXPECT_TRUE(validatePlan(p, b.steps).valid);
    EXPECT_LT(a.expanded_states, b.expanded_states);  // the heuristic prunes
  }
}

TEST(TaskPlanner, FastSearchesSolveLargeProblemsWithValidPlans) {
  const PlanningProblem p10(narrowWorkspaceScene(10, 1), {});
  const PlanResult w = plan(p10, SearchOptions{});  // auto: weighted A* beyond 6 objects
  EXPECT_EQ(w.method, SearchMethod::kWeightedAStar);
  ASSERT_TRUE(w.found) << w.reason;
  EXPECT_TRUE(validatePlan(p10, w.steps).valid);
  EXPECT_LE(static_cast<int>(w.steps.size()), 2 * narrowWorkspaceOptimalLength(10, 1));
  const PlanningProblem p20(narrowWorkspaceScene(20, 3), {});
  const PlanResult g = plan(p20, with(SearchMethod::kGreedy));
  ASSERT_TRUE(g.found) << g.reason;
  EXPECT_TRUE(validatePlan(p20, g.steps).valid);
  EXPECT_GE(static_cast<int>(g.steps.size()), narrowWorkspaceOptimalLength(20, 3));
}

TEST(TaskPlanner, GivesUpAtTheStateLimit) {
  const PlanningProblem p(narrowWorkspaceScene(8, 2), {});
  SearchOptions o = with(SearchMethod::kBreadthFirst);
  o.max_states = 100;
  const PlanResult r = plan(p, o);
  EXPECT_FALSE(r.found);
  EXPECT_TRUE(r.gave_up);
  EXPECT_NE(r.reason.find("gave up"), std::string::npos);
}

// Two cubes that must swap places in a strip with room for one more on the right.
Scene swapScene(int free_locations) {
  Scene s = cubeScene(free_locations, true);
  // 8 cm apart: the fingers (reaching 4.2 cm from a cube's centre) clear the neighbour.
  s.objects = {object("a", 0, Pose2{0.03, 0.05, 0}, Pose2{0.11, 0.05, 0}),
               object("b", 0, Pose2{0.11, 0.05, 0}, Pose2{0.03, 0.05, 0})};
  return s;
}

TEST(TaskPlanner, SwapNeedsAFreeLocation) {
  const PlanningProblem with_free(swapScene(1), {});
  const PlanResult r = plan(with_free, with(SearchMethod::kAStar));
  ASSERT_TRUE(r.found);
  ASSERT_EQ(r.steps.size(), 6u);
  EXPECT_EQ(with_free.locations()[r.steps[1].location].kind, LocationKind::kFree);
  const TaskPlan tp = planTask(swapScene(0), {}, with(SearchMethod::kAStar));
  EXPECT_FALSE(tp.result.found);
  EXPECT_NE(tp.reason.find("reachable states explored"), std::string::npos) << tp.reason;
}

TEST(TaskPlanner, ValidatorChecksEveryPrecondition) {
  const PlanningProblem p(swapScene(1), {});
  const int a_s = p.slotLocation(0, 0), a_t = p.slotLocation(0, 1);
  const int b_s = p.slotLocation(1, 0), b_t = p.slotLocation(1, 1);
  const int f = p.freeLocations()[0];
  const PlanResult good = plan(p, with(SearchMethod::kAStar));
  ASSERT_TRUE(validatePlan(p, good.steps).valid);
  auto reason = [&](const std::vector<PlanStep>& steps) { return validatePlan(p, steps).reason; };
  const PlanStep pick_a{Op::kPickUp, 0, a_s, 0}, pick_b{Op::kPickUp, 1, b_s, 0};
  // Hand not empty.
  EXPECT_NE(reason({pick_a, pick_b}).find("not handEmpty"), std::string::npos);
  // Object not there.
  EXPECT_NE(reason({{Op::kPickUp, 0, a_t, 0}}).find("not objAtLoc"), std::string::npos);
  // Putting a down on b's place: occupied... a may not even stand at b's source.
  EXPECT_NE(reason({pick_a, {Op::kPutDown, 0, b_s, 0}}).find("may not stand"), std::string::npos);
  // Target occupied by b (footprint collision).
  EXPECT_NE(reason({pick_a, {Op::kPutDown, 0, a_t, 0}}).find("collision with b"), std::string::npos);
  // Not holding.
  EXPECT_NE(reason({{Op::kPutDown, 0, f, 0}}).find("not holding"), std::string::npos);
  // Free location occupied by the other object.
  EXPECT_NE(reason({pick_a, {Op::kPutDown, 0, f, 0}, pick_b, {Op::kPutDown, 1, f, 0}})
                .find("occupied by a"), std::string::npos);
  // Goal not reached.
  const Validation v = validatePlan(p, {pick_a, {Op::kPutDown, 0, f, 0}});
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.failed_step, 2);
  EXPECT_NE(v.reason.find("goal not reached"), std::string::npos);
  (void)b_t;
}

TEST(TaskPlanner, MustOccurBeforeOrdersPutDowns) {
  // Independent objects; "b first" forces b's putDown at its target before a's.
  const Scene s = twoCubesScene(0);
  const auto orders = parseAdvice(s, "b first");
  ASSERT_EQ(orders.size(), 1u);
  const PlanningProblem p(s, orders);
  const PlanResult r = plan(p, with(SearchMethod::kAStar));
  ASSERT_TRUE(r.found);
  ASSERT_EQ(r.steps.size(), 4u);
  EXPECT_EQ(r.steps[1].object, 1);
  EXPECT_EQ(r.steps[3].object, 0);
  // The reverse order is refused by the validator with the predicate's name.
  const std::vector<PlanStep> wrong = {{Op::kPickUp, 0, p.slotLocation(0, 0), 0},
                                       {Op::kPutDown, 0, p.slotLocation(0, 1), 0}};
  EXPECT_NE(validatePlan(p, wrong).reason.find("mustOccurBefore"), std::string::npos);
}

TEST(TaskPlanner, NoPlanReasonsNameTheProblem) {
  Scene s = twoCubesScene(1);
  // Contradictory advice.
  std::vector<ObjectOrder> orders = parseAdvice(s, "a before b; b before a");
  const TaskPlan contra = planTask(s, orders, {});
  EXPECT_NE(contra.reason.find("contradictory"), std::string::npos);
  EXPECT_FALSE(contra.searched);
  // Unreachable target.
  Scene far = s;
  far.objects[0].target = Pose2{0.45, 0, 0};
  far.workspace.x_max_m = 0.3;
  EXPECT_NE(planTask(far, {}, {}).reason.find("target of 'a' is unreachable"), std::string::npos);
  // Targets overlapping: blocked for good.
  Scene clash = s;
  clash.objects[1].target = Pose2{0.21, 0.01, 0};
  EXPECT_NE(planTask(clash, {}, {}).reason.find("blocked for good"), std::string::npos);
  // A good one plans.
  EXPECT_TRUE(planTask(s, {}, {}).result.found);
}

TEST(TaskPlanner, GraspIsKeptFromPickUpToPutDown) {
  const PlanningProblem p(narrowWorkspaceScene(5, 2), {});
  const PlanResult r = plan(p, with(SearchMethod::kAStar));
  ASSERT_TRUE(r.found);
  for (size_t i = 0; i + 1 < r.steps.size(); i += 2) {
    EXPECT_EQ(r.steps[i].op, Op::kPickUp);
    EXPECT_EQ(r.steps[i + 1].op, Op::kPutDown);
    EXPECT_EQ(r.steps[i].object, r.steps[i + 1].object);
    EXPECT_EQ(r.steps[i].grasp, r.steps[i + 1].grasp);
  }
}

}  // namespace
}  // namespace apprentice::task
