// Rotation estimation (3.6), the alpha-beta filter (3.6.1.1) and object learning (6.3.1).
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "host/vision/alpha_beta_filter.h"
#include "host/vision/cooccurrence_histogram.h"
#include "host/vision/object_learning.h"
#include "host/vision/rotation_estimator.h"

namespace apprentice::vision {
namespace {

// A cylinder's texture unrolled over 360 columns (1 px per degree) of random colour blobs;
// the view at angle a is the 90 columns starting at a (wrapping), as a camera sees a turning
// can.
cv::Mat panorama() {
  cv::Mat p(48, 360, CV_8UC3, cv::Scalar(200, 200, 200));
  std::mt19937 rng(11);
  for (int i = 0; i < 70; ++i) {
    cv::Scalar c(rng() % 256, rng() % 256, rng() % 256);
    cv::Point centre(int(rng() % 360), int(rng() % 48));
    cv::ellipse(p, centre, cv::Size(4 + rng() % 10, 3 + rng() % 8), double(rng() % 180), 0, 360, c, -1);
  }
  return p;
}

cv::Mat view(const cv::Mat& pano, double angle_deg) {
  const int a = ((int(std::lround(angle_deg)) % 360) + 360) % 360;
  cv::Mat v(pano.rows, 90, pano.type());
  for (int c = 0; c < 90; ++c) pano.col((a + c) % 360).copyTo(v.col(c));
  return v;
}

TEST(vision_RotationEstimator, FindsTheAngleBetweenTrainingViews) {
  const cv::Mat pano = panorama();
  std::vector<LabelledView> views;
  for (int a = -180; a < 180; a += 10) views.push_back({view(pano, a), cv::Mat(), double(a)});
  RotationParams p;
  p.clusters = 16;
  p.d_max_px = 4;
  p.sigma_deg = 5;
  auto est = RotationEstimator::train(views, parseDescriptorSpec("cch"), p);
  for (double truth : {37.0, -84.0, 151.0}) {
    auto e = est.estimate(view(pano, truth));
    double err = std::abs(std::fmod(e.angle_deg - truth + 540.0, 360.0) - 180.0);
    EXPECT_LT(err, 6.0) << "truth " << truth << " estimate " << e.angle_deg;
    EXPECT_GT(e.confidence, 1.0);
    EXPECT_EQ(e.match.size(), views.size());
  }
}

TEST(vision_RotationEstimator, OrientedBinsTellMirroredViewsApart) {
  // Labels of an asymmetric pattern and its mirror image.
  cv::Mat l(20, 20, CV_16S, cv::Scalar(0));
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) l.at<int16_t>(y, x) = int16_t(((x + y) / 3) % 2 + ((x > y) ? 2 : 0));
  cv::Mat m;
  cv::flip(l, m, 1);
  // Unoriented cooccurrence histograms cannot see the mirroring ...
  CooccurrenceLayout lay(4, 3);
  auto a = cooccurrenceCounts(l, lay), b = cooccurrenceCounts(m, lay);
  normalizeHistogram(a);
  normalizeHistogram(b);
  EXPECT_NEAR(histogramIntersection(a, b), 1.0, 1e-6);
  // ... the orientation-separated ones do (fig. 3.14).
  auto oa = orientedCooccurrenceHistogram(l, 4, 3), ob = orientedCooccurrenceHistogram(m, 4, 3);
  EXPECT_LT(histogramIntersection(oa, ob), 0.9);
  // Distance-0 pairs are excluded: a single pixel has no pairs.
  cv::Mat one(1, 1, CV_16S, cv::Scalar(2));
  auto h = orientedCooccurrenceHistogram(one, 4, 3);
  for (float v : h) EXPECT_EQ(v, 0.0f);
}

TEST(vision_AlphaBetaFilter, TracksAConstantVelocityPoseAndSmoothsNoise) {
  AlphaBetaFilter f(0.5, 0.2, 1.0 / 30);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.01);
  AlphaBetaFilter::Pose v;
  v << 0.3, -0.1, 0.05, 0.0, 0.0, 1.5;  // m/s and rad/s
  AlphaBetaFilter::Pose p0;
  p0 << 0.1, 0.2, 0.6, 0.0, 0.0, 3.0;
  double err_meas = 0, err_filt = 0, vx = 0, vyaw = 0;
  for (int k = 0; k < 200; ++k) {
    AlphaBetaFilter::Pose truth = p0 + v * (k / 30.0);
    truth[5] = std::remainder(truth[5], 2 * M_PI);  // yaw crosses +-pi
    AlphaBetaFilter::Pose z = truth;
    for (int i = 0; i < 6; ++i) z[i] += noise(rng);
    f.update(z);
    if (k >= 100) {
      AlphaBetaFilter::Pose e = f.pose() - truth;
      e[5] = std::remainder(e[5], 2 * M_PI);
      AlphaBetaFilter::Pose em = z - truth;
      em[5] = std::remainder(em[5], 2 * M_PI);
      err_filt += e.squaredNorm();
      err_meas += em.squaredNorm();
      vx += f.state()[6] / 100;
      vyaw += f.state()[11] / 100;
    }
  }
  EXPECT_LT(err_filt, 0.8 * err_meas);  // filtered pose is closer than the raw measurements
  // The rate estimates average to the true rates, also through the yaw wrap at +-pi.
  EXPECT_NEAR(vx, 0.3, 0.03);
  EXPECT_NEAR(vyaw, 1.5, 0.03);
  EXPECT_THROW(AlphaBetaFilter(0.0, 0.1, 0.1), Error);
  EXPECT_THROW(AlphaBetaFilter(0.5, 3.5, 0.1), Error);  // outside 0 < beta < 4 - 2 alpha
  EXPECT_THROW(AlphaBetaFilter(0.5, 0.1, 0.0), Error);
}

TEST(vision_ObjectLearning, DifferencingFindsThePlacedObject) {
  // A textured background; the scene adds a 30x24 object and sensor noise everywhere.
  cv::Mat bg(100, 140, CV_8UC3);
  cv::randu(bg, cv::Scalar(60, 60, 60), cv::Scalar(120, 120, 120));
  cv::GaussianBlur(bg, bg, cv::Size(5, 5), 2);
  cv::Mat scene = bg.clone();
  cv::Mat obj(24, 30, CV_8UC3, cv::Scalar(30, 200, 230));
  obj(cv::Rect(10, 8, 8, 8)).setTo(cv::Scalar(95, 90, 88));  // a patch like the background: a hole
  obj.copyTo(scene(cv::Rect(70, 40, 30, 24)));
  cv::Mat noise(scene.size(), CV_16SC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(4));
  cv::Mat s16;
  scene.convertTo(s16, CV_16SC3);
  s16 += noise;
  s16.convertTo(scene, CV_8UC3);
  auto r = learnObjectFromDifference(bg, scene);
  EXPECT_NEAR(r.box.x, 70, 3);
  EXPECT_NEAR(r.box.y, 40, 3);
  EXPECT_NEAR(r.box.width, 30, 4);
  EXPECT_NEAR(r.box.height, 24, 4);
  // The hole is filled from the original image, not left black.
  EXPECT_EQ(r.mask.at<uint8_t>(52, 84), 255);
  EXPECT_EQ(r.object.at<cv::Vec3b>(52, 84), scene.at<cv::Vec3b>(52, 84));
  EXPECT_EQ(r.object.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, 0));
  EXPECT_GT(r.theta, 12);   // above the noise
  EXPECT_LT(r.theta, 150);
  EXPECT_THROW(learnObjectFromDifference(bg, bg), Error);  // nothing changed
  EXPECT_THROW(learnObjectFromDifference(bg, scene(cv::Rect(0, 0, 50, 50)).clone()), Error);
}

}  // namespace
}  // namespace apprentice::vision
