// The HMM intention recognizer (4.3.6.4): a mixture of prefix-trained and full-grasp HMM
// recognizers over several codebooks, on a small emulated single-user set.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.h"
#include "host/grasp/evaluation.h"
#include "host/grasp/intention_recognizer.h"
#include "host/grasp/recording.h"
#include "sim/human_hand/glove_recording.h"

namespace apprentice::grasp {
namespace {

const std::vector<std::string> kFive = {"large_diameter", "small_diameter", "three_finger_thumb",
                                        "precision_disc", "platform"};

struct Data {
  std::vector<GloveRecording> train, test;
};
const Data& data() {
  static const Data d = [] {
    Data x;
    x.train = sim::synthesizeRecordings(1, kFive, 0, 6);
    x.test = sim::synthesizeRecordings(1, kFive, 6, 6);
    return x;
  }();
  return d;
}

std::vector<double> softmax(std::vector<double> ll) {
  const double m = *std::max_element(ll.begin(), ll.end());
  double z = 0;
  for (double& x : ll) z += (x = std::exp(x - m));
  for (double& x : ll) x /= z;
  return ll;
}

IntentionOptions smallOptions(int codebooks) {
  IntentionOptions o;
  o.hmm.clusters = 30;
  o.hmm.seed = 7;
  o.codebooks = codebooks;
  return o;
}

TEST(IntentionRecognizerTest, IsTheMeanOfItsMembersPosteriors) {
  // One codebook: the mixture is (prefix posterior + full-grasp posterior) / 2, each member
  // the HMM recognizer trained with the same settings on the cut or the whole grasps.
  const IntentionOptions o = smallOptions(1);
  const double f = 0.6;
  const HmmIntentionRecognizer r = HmmIntentionRecognizer::train(data().train, {f}, o);
  EXPECT_EQ(r.members(), 2);
  ASSERT_EQ(r.grasps(), kFive);
  std::vector<GloveRecording> cut;
  for (const auto& t : data().train) cut.push_back(firstFraction(t, f));
  const HmmGraspRecognizer prefix = HmmGraspRecognizer::train(cut, o.hmm);
  const HmmGraspRecognizer full = HmmGraspRecognizer::train(data().train, o.hmm);
  for (int i = 0; i < 10; ++i) {
    const GloveRecording partial = firstFraction(data().test[static_cast<size_t>(i * 3)], f);
    const auto p = r.posteriors(partial, f);
    const auto a = softmax(prefix.scores(partial)), b = softmax(full.scores(partial));
    ASSERT_EQ(p.size(), 5u);
    double sum = 0;
    for (size_t c = 0; c < p.size(); ++c) {
      EXPECT_NEAR(p[c], (a[c] + b[c]) / 2, 1e-12);
      sum += p[c];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    // The single per-fraction model is the prefix member.
    const auto s = r.singlePrefixModel(f).scores(partial), s2 = prefix.scores(partial);
    for (size_t c = 0; c < s.size(); ++c) EXPECT_DOUBLE_EQ(s[c], s2[c]);
  }
}

TEST(IntentionRecognizerTest, FullGraspMembersScorePartialGrasps) {
  // Full-grasp members only: the forward probability of the partial grasp, which does not
  // require the final state, so it is finite for any prefix, and the type is recognized.
  IntentionOptions o = smallOptions(2);
  o.prefix_models = false;
  const HmmIntentionRecognizer r = HmmIntentionRecognizer::train(data().train, {0.3, 0.8}, o);
  EXPECT_EQ(r.members(), 2);
  EXPECT_THROW(r.singlePrefixModel(0.8), Error);
  int ok = 0;
  for (const auto& t : data().test) {
    const GloveRecording partial = firstFraction(t, 0.8);
    for (double p : r.posteriors(partial, 0.8)) EXPECT_TRUE(std::isfinite(p));
    ok += r.grasps()[static_cast<size_t>(r.classify(partial, 0.8))] == t.grasp();
  }
  EXPECT_GE(ok, 27);  // of 30
}

TEST(IntentionRecognizerTest, RecognizesAtSixtyPercent) {
  const HmmIntentionRecognizer r = HmmIntentionRecognizer::train(data().train, {0.6}, smallOptions(2));
  EXPECT_EQ(r.members(), 4);
  int ok = 0;
  for (const auto& t : data().test)
    ok += r.grasps()[static_cast<size_t>(r.classify(firstFraction(t, 0.6), 0.6))] == t.grasp();
  EXPECT_GE(ok, 27);  // of 30
}

TEST(IntentionRecognizerTest, BadOptionsAndFractionsAreRefused) {
  IntentionOptions o = smallOptions(1);
  o.codebooks = 0;
  EXPECT_THROW(HmmIntentionRecognizer::train(data().train, {0.5}, o), Error);
  o = smallOptions(1);
  o.prefix_models = o.full_grasp_models = false;
  EXPECT_THROW(HmmIntentionRecognizer::train(data().train, {0.5}, o), Error);
  o = smallOptions(1);
  EXPECT_THROW(HmmIntentionRecognizer::train(data().train, {}, o), Error);
  EXPECT_THROW(HmmIntentionRecognizer::train(data().train, {1.5}, o), Error);
  EXPECT_THROW(HmmIntentionRecognizer::train(data().train, {0.0}, o), Error);
  const HmmIntentionRecognizer r = HmmIntentionRecognizer::train(data().train, {0.5}, o);
  // Prefix members exist only for the trained fractions.
  EXPECT_THROW(r.posteriors(firstFraction(data().test[0], 0.7), 0.7), Error);
  try {
    r.posteriors(firstFraction(data().test[0], 0.7), 0.7);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fraction"), std::string::npos);
  }
}

TEST(IntentionRecognizerTest, EvaluationReportsTheMixtureAndThePerFractionModel) {
  MethodOptions o;
  o.hmm.clusters = 30;
  o.trajectory.optimize_weights = false;
  o.intention_codebooks = 1;
  const IntentionCurve c =
      evaluateIntention(data().train, data().test, kFive, {0.6, 1.0}, o);
  for (const char* m : {"hmm", "hmm_per_fraction", "trajectory", "baseline"}) {
    ASSERT_EQ(c.rates.at(m).size(), 2u) << m;
    for (double x : c.rates.at(m)) EXPECT_TRUE(x >= 0 && x <= 1) << m;
  }
  EXPECT_GE(c.rates.at("hmm")[0], 0.9);
}

}  // namespace
}  // namespace apprentice::grasp
