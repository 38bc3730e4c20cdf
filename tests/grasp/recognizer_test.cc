// The three recognizers on a small emulated single-user set (kept small so the suite is fast;
// the full experiment is `apprentice grasp eval`).
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.h"
#include "host/grasp/evaluation.h"
#include "host/grasp/final_posture_recognizer.h"
#include "host/grasp/grasp_type.h"
#include "host/grasp/hmm_recognizer.h"
#include "host/grasp/trajectory_recognizer.h"
#include "sim/human_hand/glove_recording.h"

namespace apprentice::grasp {
namespace {

struct Data {
  std::vector<GloveRecording> train, test;
};
const Data& data() {
  static const Data d = [] {
    Data x;
    x.train = sim::synthesizeRecordings(1, graspTypeNames(), 0, 6);
    x.test = sim::synthesizeRecordings(1, graspTypeNames(), 6, 4);
    return x;
  }();
  return d;
}

double rate(const GraspRecognizer& r, const std::vector<GloveRecording>& tests) {
  int ok = 0;
  for (const auto& t : tests) ok += r.grasps()[static_cast<size_t>(r.classify(t))] == t.grasp();
  return static_cast<double>(ok) / tests.size();
}

TEST(HmmRecognizerTest, RecognizesTheSingleUsersGrasps) {
  HmmRecognizerOptions o;
  HmmTrainingTimes times;
  const HmmGraspRecognizer r = HmmGraspRecognizer::train(data().train, o, &times);
  ASSERT_EQ(r.grasps(), graspTypeNames());
  EXPECT_EQ(r.codebook().clusters(), 50);
  EXPECT_EQ(r.hmm(0).states(), 5);
  // Left-to-right: no transition goes back.
  for (int i = 0; i < 10; ++i)
    EXPECT_EQ(r.hmm(i).transition().triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm(), 0.0);
  EXPECT_GE(rate(r, data().test), 0.85);
  // The file round trip gives the same scores.
  const auto back = recognizerFromProto(r.toProto(), "model");
  for (int t = 0; t < 5; ++t) {
    const auto a = r.scores(data().test[t]), b = back->scores(data().test[t]);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_DOUBLE_EQ(a[i], b[i]);
  }
}

TEST(HmmRecognizerTest, CorruptModelsAreRejected) {
  HmmRecognizerOptions o;
  o.clusters = 10;
  const GraspRecognizerModel m = HmmGraspRecognizer::train(data().train, o).toProto();
  GraspRecognizerModel bad = m;
  bad.mutable_hmm()->mutable_codebook()->RemoveLast();
  EXPECT_THROW(recognizerFromProto(bad, "m.pb"), Error);
  bad = m;
  bad.mutable_hmm()->set_grasps(3, "fist");
  EXPECT_THROW(recognizerFromProto(bad, "m.pb"), Error);
  bad = m;
  bad.mutable_hmm()->mutable_hmms(2)->set_transition(0, 5.0);
  EXPECT_THROW(recognizerFromProto(bad, "m.pb"), Error);
  EXPECT_THROW(recognizerFromProto(GraspRecognizerModel{}, "m.pb"), Error);
}

TEST(HmmRecognizerTest, EmissionSmoothingIsBTimesTheCodebookKernel) {
  HmmRecognizerOptions o;
  o.emission_smoothing_m = 0;
  const HmmGraspRecognizer plain = HmmGraspRecognizer::train(data().train, o);
  o.emission_smoothing_m = 0.02;
  const HmmGraspRecognizer smooth = HmmGraspRecognizer::train(data().train, o);
  EXPECT_DOUBLE_EQ(smooth.emissionSmoothing(), 0.02);
  // Same seed, same codebook; the smoothed B is B S with S from the centres, then the floor.
  const Eigen::MatrixXd& c = plain.codebook().centres();
  ASSERT_EQ((c - smooth.codebook().centres()).norm(), 0.0);
  Eigen::MatrixXd kernel(c.rows(), c.rows());
  for (Eigen::Index a = 0; a < c.rows(); ++a)
    for (Eigen::Index b = 0; b < c.rows(); ++b)
      kernel(a, b) = std::exp(-(c.row(a) - c.row(b)).squaredNorm() / (2 * 0.02 * 0.02));
  for (Eigen::Index a = 0; a < c.rows(); ++a) kernel.row(a) /= kernel.row(a).sum();
  for (int i = 0; i < 10; ++i) {
    Eigen::MatrixXd expected = plain.hmm(i).emission() * kernel;
    learning::applyFloor(expected, o.baum_welch.emission_floor);
    EXPECT_LT((smooth.hmm(i).emission() - expected).cwiseAbs().maxCoeff(), 1e-12) << i;
    EXPECT_EQ(smooth.hmm(i).transition(), plain.hmm(i).transition());
    // Probability spreads to more postures.
    EXPECT_GT((smooth.hmm(i).emission().array() > 0.01).count(),
              (plain.hmm(i).emission().array() > 0.01).count());
  }
  // The model file holds the smoothed emissions: same scores after the round trip.
  const auto back = recognizerFromProto(smooth.toProto(), "model");
  const auto a = smooth.scores(data().test[1]), b = back->scores(data().test[1]);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_DOUBLE_EQ(a[i], b[i]);
}

TEST(HmmRecognizerTest, SmoothingIsChosenByCrossValidationOnTheTrainingUsers) {
  HmmRecognizerOptions o;  // h chosen
  HmmModelSelection one;
  HmmGraspRecognizer::train(data().train, o, nullptr, &one);
  EXPECT_EQ(one.folds, "trials");  // a single user: trials dealt into 5 folds
  EXPECT_EQ(one.fold_count, 5);
  // Two users: leave one user out.
  std::vector<GloveRecording> two = sim::synthesizeRecordings(2, graspTypeNames(), 0, 3);
  const auto more = sim::synthesizeRecordings(3, graspTypeNames(), 0, 3);
  two.insert(two.end(), more.begin(), more.end());
  HmmModelSelection sel;
  const HmmGraspRecognizer r = HmmGraspRecognizer::train(two, o, nullptr, &sel);
  EXPECT_EQ(sel.folds, "users");
  EXPECT_EQ(sel.fold_count, 2);
  ASSERT_EQ(sel.candidates.size(), o.smoothing_candidates_m.size());
  // The chosen width has the best held-out rate (ties: best posterior, then the first).
  double best = 0;
  for (const auto& c : sel.candidates) best = std::max(best, c.rate);
  EXPECT_DOUBLE_EQ(sel.cv_rate, best);
  bool listed = false;
  for (const auto& c : sel.candidates) {
    listed = listed || (c.smoothing_m == sel.smoothing_m && c.rate == sel.cv_rate);
    EXPECT_GE(c.posterior, 0.0);
    EXPECT_LE(c.posterior, 1.0);
    if (c.rate == best) {
      EXPECT_LE(c.posterior, sel.cv_posterior + 1e-12);
    }
  }
  EXPECT_TRUE(listed);
  EXPECT_DOUBLE_EQ(r.emissionSmoothing(), sel.smoothing_m);
  // A fixed width is no choice at all; bad widths are refused.
  o.emission_smoothing_m = 0.01;
  HmmModelSelection none;
  HmmGraspRecognizer::train(two, o, nullptr, &none);
  EXPECT_TRUE(none.candidates.empty());
  EXPECT_DOUBLE_EQ(none.smoothing_m, 0.01);
  o.emission_smoothing_m = NAN;
  EXPECT_THROW(HmmGraspRecognizer::train(two, o), Error);
  o.emission_smoothing_m = -1;
  o.smoothing_candidates_m = {0.01, -0.02};
  EXPECT_THROW(HmmGraspRecognizer::train(two, o), Error);
}

TEST(TrajectoryRecognizerTest, LearnsWeightsAndVotes) {
  TrajectoryRecognizerOptions o;
  o.restarts = 2;
  o.iterations = 40;
  const TrajectoryGraspRecognizer r = TrajectoryGraspRecognizer::train(data().train, o);
  ASSERT_EQ(r.weights().size(), 12u);
  for (double w : r.weights()) {
    EXPECT_GE(w, 0.0);
    EXPECT_LE(w, 2.0);
  }
  // Threshold accepting never ends below where it started (all weights 1).
  TrajectoryRecognizerOptions flat = o;
  flat.optimize_weights = false;
  const TrajectoryGraspRecognizer r1 = TrajectoryGraspRecognizer::train(data().train, flat);
  EXPECT_GE(r.crossValidationRate(), r1.crossValidationRate());
  // Far better than chance (0.1) on new grasps: the arm trajectory carries grasp information.
  EXPECT_GE(rate(r, data().test), 0.4);
  const auto back = recognizerFromProto(r.toProto(), "model");
  const auto a = r.scores(data().test[0]), b = back->scores(data().test[0]);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_DOUBLE_EQ(a[i], b[i]);
}

TEST(TrajectoryRecognizerTest, IgnoresWhereTheGraspHappens) {
  TrajectoryRecognizerOptions o;
  o.optimize_weights = false;
  const TrajectoryGraspRecognizer r = TrajectoryGraspRecognizer::train(data().train, o);
  // Moving and turning the whole demonstration leaves the scores unchanged (4.3.5.1).
  GloveRecording moved = data().test[3];
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d shift(0.3, -0.2, 0.1);
  for (auto& f : *moved.mutable_frames())
    for (auto& s : *f.mutable_sensors()) {
      const Eigen::Vector3d p = turn * Eigen::Vector3d(s.x_m(), s.y_m(), s.z_m()) + shift;
      const Eigen::Quaterniond q = turn * Eigen::Quaterniond(s.qw(), s.qx(), s.qy(), s.qz());
      s.set_x_m(p.x()); s.set_y_m(p.y()); s.set_z_m(p.z());
      s.set_qw(q.w()); s.set_qx(q.x()); s.set_qy(q.y()); s.set_qz(q.z());
    }
  const auto a = r.scores(data().test[3]), b = r.scores(moved);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6 * std::max(1.0, std::abs(a[i])));
}

TEST(FinalPostureRecognizerTest, NearestFinalPosture) {
  const FinalPostureRecognizer r = FinalPostureRecognizer::train(data().train);
  EXPECT_GE(rate(r, data().test), 0.8);
  // A training grasp is its own nearest neighbour: distance 0.
  const auto s = r.scores(data().train[7]);
  EXPECT_DOUBLE_EQ(s[static_cast<size_t>(graspTypeIndex(data().train[7].grasp()))], 0.0);
  const auto back = recognizerFromProto(r.toProto(), "model");
  EXPECT_EQ(back->classify(data().test[2]), r.classify(data().test[2]));
}

TEST(TrainingTest, NeedsLabelledDataOfTwoTypes) {
  std::vector<GloveRecording> one(data().train.begin(), data().train.begin() + 6);  // one type
  EXPECT_THROW(HmmGraspRecognizer::train(one, HmmRecognizerOptions{}), Error);
  std::vector<GloveRecording> unlabelled = data().train;
  unlabelled[4].clear_grasp();
  EXPECT_THROW(FinalPostureRecognizer::train(unlabelled), Error);
  EXPECT_THROW(trainRecognizer("svm", data().train, MethodOptions{}), Error);
}

}  // namespace
}  // namespace apprentice::grasp
