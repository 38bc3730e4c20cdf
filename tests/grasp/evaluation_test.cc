#include "host/grasp/evaluation.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "host/grasp/grasp_type.h"

namespace apprentice::grasp {
namespace {

// A score table where sample s of true type g prefers `pick` and otherwise ranks types by
// index (lower index scores higher).
ScoreTable table(const std::vector<std::pair<int, int>>& truth_pick) {
  ScoreTable t;
  for (const auto& [truth, pick] : truth_pick) {
    std::vector<double> row(10);
    for (int g = 0; g < 10; ++g) row[g] = -g;
    row[static_cast<size_t>(pick)] = 100;
    t.truth.push_back(truth);
    t.scores.push_back(row);
  }
  return t;
}

TEST(EvaluationTest, PerfectClassifierScoresOneEverywhere) {
  std::vector<std::pair<int, int>> tp;
  for (int g = 0; g < 10; ++g) tp.push_back({g, g});
  const SettingResult r = summarize(table(tp));
  EXPECT_DOUBLE_EQ(r.rate, 1.0);
  ASSERT_EQ(r.rate_by_types.size(), 9u);
  for (double x : r.rate_by_types) EXPECT_DOUBLE_EQ(x, 1.0);
  EXPECT_EQ(r.confusion.trace(), 10);
}

TEST(EvaluationTest, SubsetCurveCountsOnlyTheSubsetsTypes) {
  // Every type-1 sample is taken for type 0; everything else is right.
  std::vector<std::pair<int, int>> tp;
  for (int g = 0; g < 10; ++g) tp.push_back({g, g == 1 ? 0 : g});
  const SettingResult r = summarize(table(tp));
  EXPECT_DOUBLE_EQ(r.rate, 0.9);
  EXPECT_EQ(r.confusion(1, 0), 1);
  EXPECT_EQ(r.confusion(1, 1), 0);
  EXPECT_DOUBLE_EQ(r.rate_by_types.back(), 0.9);  // n = 10 is the full set
  // n = 2: the sample of type 1 is wrong only in the subset {0, 1}; elsewhere, with type 0
  // absent, its next best among the subset is ... type 1 if 1 is the lowest index present.
  // Subsets containing 1 but not 0: 1 is the lowest index, so it is right. Mean over the 45
  // pairs: the pair {0,1} has rate 1/2, all other pairs 1 -> (44 + 0.5) / 45.
  EXPECT_NEAR(r.rate_by_types[0], 44.5 / 45, 1e-12);
}

TEST(EvaluationTest, EmptyTableIsAnError) { EXPECT_THROW(summarize(ScoreTable{}), Error); }

}  // namespace
}  // namespace apprentice::grasp
