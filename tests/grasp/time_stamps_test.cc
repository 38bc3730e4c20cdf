// The recognizers' features go by the frames' time stamps, not by their index: a glove whose
// samples jitter in time or get lost gives the same trajectories as one sampled evenly.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "host/grasp/features.h"
#include "host/grasp/recording.h"

namespace apprentice::grasp {
namespace {

constexpr double kPeriodUs = 1e6 / 30;

// A recording of a hand moving as motion(t_s), sampled at the given instants (s).
template <class Motion>
GloveRecording sampled(const std::vector<double>& instants_s, Motion motion) {
  GloveRecording rec;
  rec.set_rate_hz(30);
  for (double t : instants_s) {
    link::GloveSample* f = rec.add_frames();
    f->set_time_us(static_cast<uint64_t>(std::llround(t * 1e6)));
    const Eigen::Vector3d p = motion(t);
    for (int k = 0; k < 4; ++k) {
      link::Pose* s = f->add_sensors();
      // The back of the hand at p; the fingertips 5, 10, 15 cm ahead of it, the index's moving.
      const double ahead = 0.05 * k + (k == 2 ? 0.02 * p.x() : 0.0);
      s->set_x_m(p.x() + ahead);
      s->set_y_m(p.y());
      s->set_z_m(p.z());
      s->set_qw(1);
    }
  }
  return rec;
}

std::vector<double> evenInstants(int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(i / 30.0);
  return t;
}

// Instants around the 30 Hz grid by up to 10 ms, with samples 7 and 8 lost.
std::vector<double> jitteredInstants(int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) {
    if (i == 7 || i == 8) continue;
    const double jitter = i == 0 || i == n - 1 ? 0.0 : 0.010 * std::sin(2.3 * i * i);
    t.push_back(i / 30.0 + jitter);
  }
  return t;
}

Eigen::Vector3d swing(double t) { return {0.3 * std::sin(2 * M_PI * t), 0.1 * t, 0.2 * t * t}; }
Eigen::Vector3d steady(double t) { return {0.5 * t, -0.25 * t, 0.1}; }

TEST(TimeStampsTest, TheSampleClockCountsPeriodsFromTheTimeStamps) {
  // Evenly stamped at 1 us resolution (33333 and 33334 us apart): exactly 0, 1, 2, ...
  const Eigen::VectorXd even = sampleClock(sampled(evenInstants(40), steady));
  for (int i = 0; i < 40; ++i) EXPECT_EQ(even(i), i);
  // A lost sample is a gap of two periods; jitter is a fraction.
  const Eigen::VectorXd j = sampleClock(sampled(jitteredInstants(30), steady));
  EXPECT_NEAR(j(7) - j(6), 3.0, 0.7);
  EXPECT_NEAR(j(j.size() - 1), 29.0, 1e-4);
  GloveRecording bad = sampled(evenInstants(12), steady);
  bad.mutable_frames(5)->set_time_us(bad.frames(4).time_us());
  EXPECT_THROW(sampleClock(bad), Error);
  bad.set_rate_hz(0);
  EXPECT_THROW(sampleClock(bad), Error);
}

TEST(TimeStampsTest, ResamplingByTimeRecoversTheMotionWhereResamplingByIndexDoesNot) {
  const std::vector<double> instants = jitteredInstants(31);
  Eigen::MatrixXd x(static_cast<Eigen::Index>(instants.size()), 1);
  Eigen::VectorXd times(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    times(i) = instants[static_cast<size_t>(i)];
    x(i, 0) = swing(times(i)).x();
  }
  const int k = 20;
  const Eigen::MatrixXd by_time = resample(x, times, k), by_index = resample(x, k);
  double err_time = 0, err_index = 0;
  for (int i = 0; i < k; ++i) {
    const double truth = swing(1.0 * i / (k - 1)).x();
    err_time = std::max(err_time, std::abs(by_time(i, 0) - truth));
    err_index = std::max(err_index, std::abs(by_index(i, 0) - truth));
  }
  EXPECT_LT(err_time, 0.02);  // linear interpolation of a 0.3 m swing over gaps up to 0.1 s
  EXPECT_GT(err_index, 0.04);  // two lost samples shift everything after them by 2/30 s
  // Evenly sampled rows: the same as resampling by index, bit for bit.
  Eigen::VectorXd rows(x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) rows(i) = static_cast<double>(i);
  EXPECT_EQ(resample(x, rows, k), resample(x, k));
  EXPECT_THROW(resample(x, rows.head(3), k), Error);
  rows(4) = rows(3);
  EXPECT_THROW(resample(x, rows, k), Error);
}

TEST(TimeStampsTest, ArmStateRatesAreTakenOverTheTimeStamps) {
  // A hand moving at a steady 0.5 m/s: every rate is 0.5 m/s however the samples arrived.
  const Eigen::MatrixXd s = armStateTrajectory(sampled(jitteredInstants(30), steady));
  for (Eigen::Index t = 0; t < s.rows(); ++t) EXPECT_NEAR(s(t, 6), 0.5, 1e-4) << t;
}

TEST(TimeStampsTest, HmmPosturesAreOnAnEvenTimeGrid) {
  // The index fingertip moves ahead with the hand; with two samples lost and the rest
  // jittered, the HMM still sees one posture per period, evenly spaced.
  const GloveRecording j = sampled(jitteredInstants(30), steady);
  const Eigen::MatrixXd even = evenFingertipFeatureSequence(j);
  ASSERT_EQ(even.rows(), 30);
  for (Eigen::Index t = 0; t < even.rows(); ++t)
    EXPECT_NEAR(even(t, 3), 0.10 + 0.02 * steady(t / 30.0).x(), 2e-5) << t;
  // An evenly sampled recording's postures are its frames' own.
  const GloveRecording e = sampled(evenInstants(30), swing);
  EXPECT_EQ(evenFingertipFeatureSequence(e), fingertipFeatureSequence(e));
}

TEST(TimeStampsTest, APartialGraspIsCutByTimeNotByFrameCount) {
  // Ten samples two periods apart, then twenty one period apart: 39 periods in all, so the
  // first half (19.5 periods) holds 11 frames, not 15.
  std::vector<double> t;
  for (int i = 0; i < 10; ++i) t.push_back(2 * i / 30.0);
  for (int i = 0; i < 20; ++i) t.push_back((19 + i) / 30.0);
  const GloveRecording rec = sampled(t, steady);
  EXPECT_EQ(firstFraction(rec, 0.5).frames_size(), 11);
  // Evenly sampled: ceil(fraction n) frames, as before.
  const GloveRecording even = sampled(evenInstants(30), steady);
  EXPECT_EQ(firstFraction(even, 0.5).frames_size(), 15);
  EXPECT_EQ(firstFraction(even, 0.31).frames_size(), 10);
}

}  // namespace
}  // namespace apprentice::grasp
