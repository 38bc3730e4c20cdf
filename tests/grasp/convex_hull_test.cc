// The convex hull wrapper (qhull) on hulls whose answer is known, on flat point sets and on
// bad input.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Core>

#include "common/error.h"
#include "host/grasp/convex_hull.h"

namespace apprentice::grasp {
namespace {

TEST(ConvexHull, ASquareWithInteriorPointsHasFourEdgesAndAreaOne) {
  Eigen::MatrixXd p(2, 7);
  p << 0, 1, 1, 0, 0.5, 0.2, 0.7,  //
      0, 0, 1, 1, 0.5, 0.3, 0.9;
  const ConvexHull h = convexHull(p);
  ASSERT_TRUE(h.fullDimensional());
  EXPECT_EQ(h.facets.size(), 4u);
  EXPECT_NEAR(h.volume, 1.0, 1e-9);
  EXPECT_NEAR(h.depth(Eigen::Vector2d(0.5, 0.5)), 0.5, 1e-9);
  EXPECT_NEAR(h.depth(Eigen::Vector2d(0.1, 0.5)), 0.1, 1e-9);
  EXPECT_LT(h.depth(Eigen::Vector2d(2, 0.5)), 0);
  for (const HullFacet& f : h.facets) {
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
    EXPECT_LE(f.normal.dot(Eigen::Vector2d(0.5, 0.5)) + f.offset, 0);  // outward normals
  }
}

TEST(ConvexHull, ASixCubeHasVolumeSixtyFourAndDepthOneAtItsCentre) {
  Eigen::MatrixXd p(6, 64);
  for (int i = 0; i < 64; ++i)
    for (int d = 0; d < 6; ++d) p(d, i) = (i >> d) & 1 ? 1.0 : -1.0;
  const ConvexHull h = convexHull(p);
  ASSERT_TRUE(h.fullDimensional());
  EXPECT_NEAR(h.volume, 64.0, 1e-9);
  EXPECT_NEAR(h.depth(Eigen::VectorXd::Zero(6)), 1.0, 1e-9);
}

TEST(ConvexHull, ACrossPolytopeHasTheKnownVolumeAndInradius) {
  // The 6-D cross-polytope conv(+-e_i): volume 2^6 / 6!, inradius 1 / sqrt(6).
  Eigen::MatrixXd p(6, 12);
  p << Eigen::MatrixXd::Identity(6, 6), -Eigen::MatrixXd::Identity(6, 6);
  const ConvexHull h = convexHull(p);
  EXPECT_EQ(h.facets.size(), 64u);
  EXPECT_NEAR(h.volume, 64.0 / 720.0, 1e-9);
  EXPECT_NEAR(h.depth(Eigen::VectorXd::Zero(6)), 1 / std::sqrt(6.0), 1e-9);
}

TEST(ConvexHull, LowerDimensionalPointsGiveNoVolumeAndNoCrash) {
  Eigen::MatrixXd plane(3, 5);  // all in z = 1
  plane << 0, 1, 0, 1, 0.5,  //
      0, 0, 1, 1, 0.5,       //
      1, 1, 1, 1, 1;
  const ConvexHull h = convexHull(plane);
  EXPECT_FALSE(h.fullDimensional());
  EXPECT_EQ(h.affine_rank, 2);
  EXPECT_EQ(h.volume, 0);
  EXPECT_TRUE(h.facets.empty());
  EXPECT_LT(h.depth(Eigen::Vector3d(0.5, 0.5, 1)), 0);  // no interior at all

  Eigen::MatrixXd few = Eigen::MatrixXd::Random(6, 4);  // fewer than d + 1 points
  EXPECT_FALSE(convexHull(few).fullDimensional());
  Eigen::MatrixXd same = Eigen::MatrixXd::Ones(4, 9);
  EXPECT_EQ(convexHull(same).affine_rank, 0);
}

TEST(ConvexHull, NearlyFlatPointsAreHandled) {
  // A 3-D box 1e-7 thick: full-dimensional (volume 1e-7) or reported flat, never a crash.
  Eigen::MatrixXd p(3, 8);
  for (int i = 0; i < 8; ++i) p.col(i) << (i & 1), (i >> 1) & 1, 1e-7 * ((i >> 2) & 1);
  const ConvexHull h = convexHull(p);
  if (h.fullDimensional()) {
    EXPECT_NEAR(h.volume, 1e-7, 1e-12);
  }
}

TEST(ConvexHull, BadPointsAreRejected) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Random(3, 10);
  p(1, 4) = std::nan("");
  EXPECT_THROW(convexHull(p), Error);
  EXPECT_THROW(convexHull(Eigen::MatrixXd(0, 5)), Error);
}

}  // namespace
}  // namespace apprentice::grasp
