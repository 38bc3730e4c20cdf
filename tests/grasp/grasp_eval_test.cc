// grasp eval as a library function (host/grasp/grasp_eval.h) on a small set of emulated users
// (sim/human_hand, the source the command line passes).
#include "host/grasp/grasp_eval.h"

#include <gtest/gtest.h>

#include <google/protobuf/util/message_differencer.h>

#include "host/cli/synthetic_sources.h"
#include "tests/common/expect_error.h"

namespace apprentice::grasp {
namespace {

const RecordingSource emulated = cli::emulatedRecordings;

// Two grasps per type and user to train and test, few clusters, a short weight search.
GraspEvalOptions small() {
  GraspEvalOptions o;
  o.seed = 1;
  o.single_per_grasp = 4;
  o.multi_train = 2;
  o.multi_test = 1;
  o.hmm.clusters = 8;
  o.restarts = 1;
  o.iterations = 5;
  o.intention_codebooks = 1;
  return o;
}

// Counts of a confusion matrix: per row, and right (on the diagonal).
void expectConfusion(const google::protobuf::ListValue& m, int per_type, double rate, const std::string& what) {
  ASSERT_EQ(m.values_size(), 10) << what;
  int right = 0, total = 0;
  for (int i = 0; i < 10; ++i) {
    const auto& row = m.values(i).list_value();
    ASSERT_EQ(row.values_size(), 10) << what;
    int sum = 0;
    for (int j = 0; j < 10; ++j) {
      EXPECT_GE(row.values(j).number_value(), 0) << what;
      sum += static_cast<int>(row.values(j).number_value());
    }
    EXPECT_EQ(sum, per_type) << what << " row " << i;
    right += static_cast<int>(row.values(i).number_value());
    total += sum;
  }
  EXPECT_DOUBLE_EQ(static_cast<double>(right) / total, rate) << what;
}

void expectRates(const google::protobuf::RepeatedField<double>& r, int n, const std::string& what) {
  ASSERT_EQ(r.size(), n) << what;
  for (double x : r) {
    EXPECT_GE(x, 0.0) << what;
    EXPECT_LE(x, 1.0) << what;
  }
}

TEST(GraspEvalTest, SmallEvaluationHasConsistentFiguresAndIsRepeatable) {
  const GraspEvalReport r = evaluateGrasps(small(), emulated);
  ASSERT_EQ(r.grasps_size(), 10);
  ASSERT_EQ(r.fractions_size(), 10);
  ASSERT_EQ(r.types_size(), 9);
  EXPECT_EQ(r.types(0), 2u);
  EXPECT_EQ(r.types(8), 10u);
  EXPECT_EQ(r.intention_grasps_size(), 5);
  for (const auto* m : {&r.hmm(), &r.trajectory(), &r.baseline()}) {
    expectConfusion(m->single_user_confusion(), 2, m->single_user(), "single user");
    expectConfusion(m->multi_user_confusion(), 1, m->multi_user(), "multi user");
    expectRates(m->single_user_by_types(), 9, "single by types");
    expectRates(m->multi_user_by_types(), 9, "multi by types");
    EXPECT_DOUBLE_EQ(m->single_user_by_types(8), m->single_user());  // n = 10: all types
    EXPECT_DOUBLE_EQ(m->multi_user_by_types(8), m->multi_user());
    expectRates(m->intention_single_user(), 10, "intention single");
    expectRates(m->intention_multi_user(), 10, "intention multi");
  }
  EXPECT_TRUE(r.hmm().has_per_fraction());
  expectRates(r.hmm().per_fraction().intention_single_user_per_fraction(), 10, "per fraction");
  EXPECT_FALSE(r.trajectory().has_per_fraction());
  EXPECT_FALSE(r.baseline().has_per_fraction());
  EXPECT_EQ(r.users().single_user(), 1u);
  ASSERT_EQ(r.users().multi_train_size(), 2);
  EXPECT_EQ(r.users().multi_train(1), 3u);
  EXPECT_EQ(r.users().multi_test(), 4u);
  EXPECT_EQ(r.training_time().training_recordings(), 20u);
  EXPECT_EQ(r.trajectory_weights_single_user_size(), 12);
  EXPECT_FALSE(r.has_plots());

  // The same options and users give the same figures (all but the training times).
  GraspEvalReport again = evaluateGrasps(small(), emulated);
  again.clear_training_time();
  GraspEvalReport first = r;
  first.clear_training_time();
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(first, again));
}

TEST(GraspEvalTest, StyledUsersAreRecognizedWellAboveChance) {
  // Development users of style configuration 1 (docs/grasp.md), a small evaluation: 5 train
  // and 5 test grasps per type for the single user, 4 per type by each training user and 3 by
  // the test user. Chance is 10%.
  GraspEvalOptions o = small();
  o.seed = 1001;
  o.single_per_grasp = 10;
  o.multi_train = 4;
  o.multi_test = 3;
  o.hmm.clusters = 20;
  o.restarts = 0;
  sim::StyleConfig styles;
  o.styled_users = cli::styledUsersReport(styles, {1001, 1002, 1003, 1004});
  const GraspEvalReport r = evaluateGrasps(o, cli::styledRecordingSource(styles));
  EXPECT_GE(r.hmm().single_user(), 0.8);
  EXPECT_GE(r.hmm().multi_user(), 0.45);
  EXPECT_GE(r.baseline().single_user(), 0.7);
  ASSERT_TRUE(r.has_styled_users());
  EXPECT_EQ(r.styled_users().style_seed(), 1u);
  EXPECT_EQ(r.styled_users().ways_size(), 40);  // four users, ten types
  // The styled users are not the unstyled ones: other recordings, other figures.
  const auto styled = cli::styledRecordingSource(styles)(1001, {"medium_wrap"}, 0, 1);
  const auto plain = emulated(1001, {"medium_wrap"}, 0, 1);
  EXPECT_NE(styled[0].SerializeAsString(), plain[0].SerializeAsString());
  // A bad style configuration is refused with a clear error.
  styles.drop_probability = 0.5;
  test::expectErrorNaming([&] { cli::styledRecordingSource(styles)(1, {"medium_wrap"}, 0, 1); }, "drop probability");
}

TEST(GraspEvalTest, BadOptionsAreRefusedBeforeAnyRecordingIsMade) {
  const RecordingSource never = [](uint64_t, const std::vector<std::string>&, int, int) -> std::vector<GloveRecording> {
    ADD_FAILURE() << "the source was asked for recordings";
    return {};
  };
  // Each option spoilt in turn: the error names it.
  const std::pair<const char*, void (*)(GraspEvalOptions&)> spoilt[] = {
      {"--single-per-grasp", [](GraspEvalOptions& o) { o.single_per_grasp = 5; }},
      {"--multi-test", [](GraspEvalOptions& o) { o.multi_test = 0; }},
      {"--clusters", [](GraspEvalOptions& o) { o.hmm.clusters = 1; }},
      {"--emission-floor", [](GraspEvalOptions& o) { o.emission_floor = 0.5; }},
      {"nothing", [](GraspEvalOptions& o) { o.intention_grasps = "large_diameter,nothing"; }},
      {"--seed", [](GraspEvalOptions& o) { o.seed = uint64_t{1} << 40; }}};
  for (const auto& [option, spoil] : spoilt) {
    GraspEvalOptions o = small();
    spoil(o);
    test::expectErrorNaming([&] { evaluateGrasps(o, never); }, option);
  }
}

}  // namespace
}  // namespace apprentice::grasp
