// State generation (eqs. 5.1, 5.2) and task generalization (section 5.4.3).
#include <gtest/gtest.h>

#include "common/error.h"
#include "host/task/task_model.h"

namespace apprentice::task {
namespace {

DemonstrationRecord demo(std::vector<ObservedMove> moves) { return DemonstrationRecord{std::move(moves), {}}; }

const GeneratedState& stateOf(const StateGeneration& g, const std::string& object, int nth = 0) {
  for (const GeneratedState& s : g.states)
    if (s.object == object && nth-- == 0) return s;
  throw std::runtime_error("no state for " + object);
}

TEST(TaskStateGeneration, RelativeWhenTheOffsetIsSteadierThanThePosition) {
  // eq. 5.1: the plate moves a little (less than the cluster distance, so it stays one
  // state); the knife is always 10 cm to its right, the glass always at one absolute place.
  std::vector<DemonstrationRecord> d;
  const double plate_x[] = {0.50, 0.53, 0.56};
  for (double px : plate_x)
    d.push_back(demo({{"plate", px, 0.2, 0}, {"knife", px + 0.10, 0.2 + 0.001 * px, 90},
                      {"glass", 0.4, 0.5 + 0.001 * px, 0}}));
  const StateGeneration g = generateStates(d);
  ASSERT_EQ(g.states.size(), 3u);
  const GeneratedState& knife = stateOf(g, "knife");
  ASSERT_TRUE(knife.position_relative_to.has_value());
  EXPECT_EQ(*knife.position_relative_to, "plate");
  EXPECT_NEAR(knife.x_m, 0.10, 1e-9);
  EXPECT_FALSE(knife.orientation_relative_to.has_value());  // plate's angle is 0 anyway: tie
  EXPECT_NEAR(knife.theta_deg, 90, 1e-9);
  const GeneratedState& glass = stateOf(g, "glass");
  EXPECT_FALSE(glass.position_relative_to.has_value());
  EXPECT_NEAR(glass.x_m, 0.4, 1e-9);
  EXPECT_NEAR(stateOf(g, "plate").x_m, 0.53, 1e-9);
  EXPECT_FALSE(stateOf(g, "plate").position_relative_to.has_value());  // nothing placed before
  for (const auto& seq : g.sequences) EXPECT_EQ(seq, (std::vector<std::string>{"A", "B", "C"}));
}

TEST(TaskStateGeneration, OrientationIsChosenSeparately) {
  // The cup stands at a fixed place but turned like the saucer-less tray beside it.
  std::vector<DemonstrationRecord> d;
  for (double a : {-30.0, 20.0, 75.0})
    d.push_back(demo({{"tray", 0.1 + a * 0.001, 0.0, a}, {"cup", 0.3, 0.3, a + 5}}));
  const StateGeneration g = generateStates(d);
  const GeneratedState& cup = stateOf(g, "cup");
  EXPECT_FALSE(cup.position_relative_to.has_value());
  ASSERT_TRUE(cup.orientation_relative_to.has_value());
  EXPECT_EQ(*cup.orientation_relative_to, "tray");
  EXPECT_NEAR(cup.theta_deg, 5, 1e-9);
}

TEST(TaskStateGeneration, AnglesAverageAcrossTheWrap) {
  std::vector<DemonstrationRecord> d = {demo({{"cup", 0, 0, 179}}), demo({{"cup", 0, 0, -179}}),
                                        demo({{"cup", 0, 0, 180}})};
  const StateGeneration g = generateStates(d);
  const GeneratedState& cup = stateOf(g, "cup");
  EXPECT_NEAR(std::abs(cup.theta_deg), 180, 1e-9);
  EXPECT_LT(cup.orientation_variance_deg2, 1.0);
}

TEST(TaskStateGeneration, KMeansFindsSeveralPlacementsButNotOnePerSample) {
  // eq. 5.2: the spoon goes behind the plate twice and to its right twice (Table 5.3's D/H).
  std::vector<DemonstrationRecord> d;
  const double offsets[][2] = {{0.0, 0.10}, {0.15, 0.0}, {0.005, 0.105}, {0.152, 0.004}};
  for (int k = 0; k < 4; ++k)
    d.push_back(demo({{"plate", 0.5 + 0.01 * k, 0.4, 0},
                      {"spoon", 0.5 + 0.01 * k + offsets[k][0], 0.4 + offsets[k][1], 0}}));
  StateGenerationOptions o;
  o.min_cluster_distance_m = 0.05;
  const StateGeneration g = generateStates(d, o);
  ASSERT_EQ(g.states.size(), 3u);
  const GeneratedState& s1 = stateOf(g, "spoon", 0);
  const GeneratedState& s2 = stateOf(g, "spoon", 1);
  EXPECT_EQ(s1.samples + s2.samples, 4);
  EXPECT_EQ(s1.samples, 2);
  EXPECT_EQ(s1.position_relative_to.value_or(""), "plate");
  EXPECT_EQ(g.sequences[0][1], g.sequences[2][1]);
  EXPECT_EQ(g.sequences[1][1], g.sequences[3][1]);
  EXPECT_NE(g.sequences[0][1], g.sequences[1][1]);
  // With a threshold wider than the two placements are apart, they merge into one state.
  o.min_cluster_distance_m = 0.5;
  EXPECT_EQ(generateStates(d, o).states.size(), 2u);
}

TEST(TaskStateGeneration, ReferencesOnlyObjectsAlreadyPlaced) {
  // b is placed first, a second; b could be "relative to a" only if a were placed before it.
  std::vector<DemonstrationRecord> d;
  for (double x : {0.1, 0.2, 0.3}) d.push_back(demo({{"b", x + 0.05, 0, 0}, {"a", x, 0, 0}}));
  const StateGeneration g = generateStates(d);
  EXPECT_FALSE(stateOf(g, "b").position_relative_to.has_value());
  EXPECT_EQ(stateOf(g, "a").position_relative_to.value_or(""), "b");
}

TEST(TaskGeneralization, RemovesContradictionsLikeFig5_10) {
  // Two demonstrations that order B and E differently: B<E and E<B are removed.
  const std::vector<std::vector<LabelledStep>> seqs = {
      {{"A", "a"}, {"B", "b"}, {"E", "e"}, {"G", "g"}},
      {{"A", "a"}, {"E", "e"}, {"B", "b"}, {"G", "g"}}};
  const Generalization g = generalizeTask(seqs);
  const std::vector<Constraint> want = {{"A", "B"}, {"A", "E"}, {"A", "G"}, {"B", "G"}, {"E", "G"}};
  EXPECT_EQ(g.constraints, want);
  ASSERT_EQ(g.contradictions.size(), 1u);
  EXPECT_EQ(g.contradictions[0], (Constraint{"B", "E"}));
}

TEST(TaskGeneralization, PickAndPlaceKeepsOnlyFinalStates) {
  const std::vector<std::vector<LabelledStep>> seqs = {{{"A", "box"}, {"B", "tape"}, {"C", "box"}}};
  const Generalization pp = generalizeTask(seqs, true);
  EXPECT_EQ(pp.goal, (std::vector<std::string>{"B", "C"}));
  EXPECT_EQ(pp.superseded, (std::vector<std::string>{"A"}));
  EXPECT_EQ(pp.constraints, (std::vector<Constraint>{{"B", "C"}}));
  const Generalization all = generalizeTask(seqs, false);
  EXPECT_EQ(all.constraints.size(), 3u);
  EXPECT_EQ(all.goal.size(), 3u);
}

TEST(TaskGeneralization, LabelOrderIsSpreadsheetLike) {
  EXPECT_TRUE(labelLess("Z", "AA"));
  EXPECT_TRUE(labelLess("A", "B"));
  EXPECT_FALSE(labelLess("AB", "Z"));
}

}  // namespace
}  // namespace apprentice::task
