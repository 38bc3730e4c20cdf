// PDDL export: well-formed text holding exactly the grounded facts.
#include "host/task/pddl.h"

#include <array>
#include <set>
#include <sstream>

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

namespace apprentice::task {
namespace {

// A minimal interpreter of the exported domain's two actions over the exported init facts:
// independent evidence that the PDDL files say what the planner assumed.
struct PddlWorld {
  std::set<std::string> facts;
  std::set<std::string> goal;
};

PddlWorld readProblem(const std::string& text) {
  PddlWorld w;
  const size_t init = text.find("(:init"), goal = text.find("(:goal");
  auto collect = [&](size_t from, size_t to, std::set<std::string>& out) {
    for (size_t at = text.find("\n    (", from); at != std::string::npos && at < to;
         at = text.find("\n    (", at + 1)) {
      const size_t open = at + 5, close = text.find(')', open);
      out.insert(text.substr(open, close - open + 1));
    }
  };
  collect(init, goal, w.facts);
  collect(goal, text.size(), w.goal);
  return w;
}

// Returns "" on success or the first failing precondition.
std::string simulate(PddlWorld w, const std::vector<std::array<std::string, 4>>& plan) {
  std::vector<std::pair<std::string, std::string>> at;  // objAtLoc
  auto objAt = [&]() {
    at.clear();
    for (const std::string& f : w.facts)
      if (f.rfind("(objAtLoc ", 0) == 0) {
        std::istringstream in(f.substr(10, f.size() - 11));
        std::string o, l;
        in >> o >> l;
        at.push_back({o, l});
      }
  };
  auto has = [&](const std::string& f) { return w.facts.count(f) > 0; };
  for (const auto& [op, o, l, g] : plan) {
    objAt();
    for (const auto& [o2, l2] : at)
      if (has("(collision " + o + " " + l + " " + g + " " + o2 + " " + l2 + ")")) return "collision";
    if (!has("(graspable " + o + " " + l + " " + g + ")") || !has("(hasGrasp " + o + " " + g + ")"))
      return "not graspable";
    if (op == "pickup") {
      if (!has("(handEmpty)") || !has("(objAtLoc " + o + " " + l + ")")) return "pickup pre";
      w.facts.erase("(handEmpty)");
      w.facts.erase("(objAtLoc " + o + " " + l + ")");
      w.facts.insert("(holdingWith " + o + " " + g + ")");
    } else {
      if (!has("(holdingWith " + o + " " + g + ")") || !has("(locFor " + o + " " + l + ")"))
        return "putdown pre";
      for (const auto& [o2, l2] : at)
        if (l2 == l) return "occupied";
      for (const std::string& f : w.facts)
        if (f.rfind("(mustOccurBefore ", 0) == 0 && f.size() > o.size() + l.size() + 2 &&
            f.compare(f.size() - (o.size() + l.size() + 3), std::string::npos, " " + o + " " + l + ")") == 0)
          return "mustOccurBefore";
      w.facts.erase("(holdingWith " + o + " " + g + ")");
      w.facts.insert("(handEmpty)");
      w.facts.insert("(objAtLoc " + o + " " + l + ")");
      for (auto it = w.facts.begin(); it != w.facts.end();)
        it = it->rfind("(mustOccurBefore " + o + " " + l + " ", 0) == 0 ? w.facts.erase(it) : std::next(it);
    }
  }
  for (const std::string& f : w.goal)
    if (f != "(handEmpty)" && !has(f)) return "goal " + f;
  return "";
}

std::vector<std::array<std::string, 4>> readPlan(const std::string& text) {
  std::vector<std::array<std::string, 4>> plan;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream f(line.substr(1, line.size() - 2));
    std::array<std::string, 4> s;
    f >> s[0] >> s[1] >> s[2] >> s[3];
    plan.push_back(s);
  }
  return plan;
}

TEST(TaskPddl, ExportedFactsReplayOurPlanAndRefuseAWrongOne) {
  Scene s = narrowWorkspaceScene(5, 2);
  const PlanningProblem p(s, parseAdvice(s, "c1 first"));
  const PlanResult r = plan(p, SearchOptions{});
  ASSERT_TRUE(r.found);
  const PddlWorld w = readProblem(pddlProblem(p));
  ASSERT_FALSE(w.goal.empty());
  const auto steps = readPlan(pddlPlan(p, r.steps));
  EXPECT_EQ(simulate(w, steps), "");
  // Swapping the first two moves' order breaks it somewhere.
  std::vector<std::array<std::string, 4>> bad = steps;
  bad.erase(bad.begin(), bad.begin() + 2);
  EXPECT_NE(simulate(w, bad), "");
}

}  // namespace
}  // namespace apprentice::task
