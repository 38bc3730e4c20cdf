// PDDL export: well-formed text holding exactly the grounded facts.
#include "host/task/pddl.h"

#include <gtest/gtest.h>

#include "host/task/bench.h"
#include "host/task/task_planning.h"

namespace apprentice::task {
namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

bool balanced(const std::string& text) {
  int depth = 0;
  for (char c : text) {
    depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    if (depth < 0) return false;
  }
  return depth == 0;
}

TEST(TaskPddl, DomainHasBothOperatorsAndAllPredicates) {
  const std::string d = pddlDomain();
  EXPECT_TRUE(balanced(d));
  EXPECT_EQ(count(d, "(:action "), 2);
  for (const char* p : {"(handEmpty)", "(holding ?o", "(objAtLoc ?o", "(graspable ?o", "(collision ?o1",
                        "(mustOccurBefore ?o1"})
    EXPECT_GT(count(d, p), 0) << p;
}

TEST(TaskPddl, ProblemListsTheGroundedFacts) {
  Scene s = narrowWorkspaceScene(4, 5);
  const auto orders = parseAdvice(s, "c0 first");
  const PlanningProblem p(s, orders);
  const std::string text = pddlProblem(p, "narrow 4");
  EXPECT_TRUE(balanced(text));
  EXPECT_NE(text.find("(define (problem narrow_4)"), std::string::npos);
  int collisions = 0, graspable = 0;
  for (int o1 = 0; o1 < p.numObjects(); ++o1)
    for (int s1 = 0; s1 < p.numSlots(); ++s1)
      for (int g = 0; g < p.numGrasps(o1); ++g) {
        graspable += p.graspable(o1, s1, g) ? 1 : 0;
        for (int o2 = 0; o2 < p.numObjects(); ++o2)
          for (int s2 = 0; s2 < p.numSlots(); ++s2)
            collisions += (o2 != o1 && p.collision(o1, s1, g, o2, s2)) ? 1 : 0;
      }
  EXPECT_GT(collisions, 0);
  EXPECT_EQ(count(text, "(collision "), collisions);
  EXPECT_EQ(count(text, "(graspable "), graspable);
  EXPECT_EQ(count(text, "(mustOccurBefore "), static_cast<int>(p.constraints().size()));
  EXPECT_EQ(count(text, "(objAtLoc "), 2 * p.numObjects());  // init + goal
  const PlanResult r = plan(p, SearchOptions{});
  ASSERT_TRUE(r.found);
  const std::string plan_text = pddlPlan(p, r.steps);
  EXPECT_EQ(count(plan_text, "\n"), static_cast<int>(r.steps.size()));
  EXPECT_EQ(plan_text.rfind("(pickup c0 loc_c0_s", 0) == 0 || plan_text.find("(pickup ") == 0, true);
}

TEST(TaskPddl, NamesAreSanitized) {
  EXPECT_EQ(pddlName("Box #1"), "box__1");
  EXPECT_EQ(pddlName("1st"), "n1st");
}

}  // namespace
}  // namespace apprentice::task
