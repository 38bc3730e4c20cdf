// bench planner as a library function (host/task/bench.h) with a small baseline budget.
#include "host/task/bench.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace apprentice::task {
namespace {

TEST(TaskPlannerBench, PlansAreShortestAndTheBaselineStopsAtItsBudget) {
  PlannerBenchOptions o;
  o.baseline_max_states = 1000;
  o.repetitions = 1;
  const PlannerBenchReport r = runPlannerBenchmark(o);
  EXPECT_EQ(r.seed(), 1u);
  EXPECT_EQ(r.baseline_max_states(), 1000u);
  EXPECT_EQ(r.repetitions(), 1u);
  ASSERT_EQ(r.rows_size(), 5);
  const unsigned objects[] = {3, 5, 10, 15, 20};
  for (int i = 0; i < 5; ++i) {
    const auto& row = r.rows(i);
    EXPECT_EQ(row.objects(), objects[i]);
    EXPECT_EQ(row.plan_length(), row.optimal_length()) << row.objects();
    EXPECT_GT(row.expanded_states(), 0u);
    EXPECT_GE(row.time_ms(), 0.0);
    // Breadth-first search is optimal when it finishes, and gives up within its budget.
    if (row.has_baseline_plan_length()) {
      EXPECT_EQ(row.baseline_plan_length().value(), static_cast<int>(row.optimal_length()));
      EXPECT_TRUE(row.has_baseline_time_ms());
    } else {
      EXPECT_FALSE(row.has_baseline_time_ms());
      EXPECT_FALSE(row.has_speedup());
    }
  }
  EXPECT_TRUE(r.rows(0).has_baseline_plan_length());   // 3 objects fit in 1000 states
  EXPECT_FALSE(r.rows(4).has_baseline_plan_length());  // 20 do not
  // The searches are deterministic: the same plans and state counts again.
  const PlannerBenchReport again = runPlannerBenchmark(o);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(again.rows(i).plan_length(), r.rows(i).plan_length());
    EXPECT_EQ(again.rows(i).expanded_states(), r.rows(i).expanded_states());
    EXPECT_EQ(again.rows(i).baseline_expanded_states(), r.rows(i).baseline_expanded_states());
    EXPECT_EQ(again.rows(i).method(), r.rows(i).method());
  }
}

TEST(TaskPlannerBench, BadOptionsAreRefused) {
  PlannerBenchOptions o;
  o.repetitions = 0;
  EXPECT_THROW(runPlannerBenchmark(o), Error);
  o = PlannerBenchOptions{};
  o.baseline_max_states = 0;
  EXPECT_THROW(runPlannerBenchmark(o), Error);
  o.baseline_max_states = int64_t{1} << 33;  // would not print as a 32-bit count
  EXPECT_THROW(runPlannerBenchmark(o), Error);
}

}  // namespace
}  // namespace apprentice::task
