// The convex hull of a point set in d dimensions, by Debian's reentrant qhull: the facets'
// hyperplanes and the volume, which is what the grasp wrench space (thesis 4.4.4.1) needs.
#pragma once
#include <vector>

#include <Eigen/Core>

namespace apprentice::grasp {

/// One facet of a convex hull: the hyperplane normal . x + offset = 0 with a unit normal
/// pointing out of the hull, so points of the hull have normal . x + offset <= 0.
struct HullFacet {
  Eigen::VectorXd normal;  ///< unit outward normal, d entries
  double offset = 0;       ///< the hyperplane's offset (its signed distance from the origin is -offset)
};

/// The convex hull of points, or what is known of it when they span fewer than d dimensions.
struct ConvexHull {
  int dimension = 0;               ///< d: the points' dimension
  int affine_rank = 0;             ///< dimension of the points' affine hull (0 .. d)
  std::vector<HullFacet> facets;   ///< the hull's facets; empty unless fullDimensional()
  double volume = 0;               ///< d-dimensional volume; 0 unless fullDimensional()

  /// True when the points span all d dimensions, so the hull has facets and a volume.
  bool fullDimensional() const { return dimension > 0 && affine_rank == dimension; }

  /// How deep x lies inside the hull: the distance from x to the nearest facet's hyperplane,
  /// negative when x is outside. -infinity when the hull is not full-dimensional (it has no
  /// interior). x must have `dimension` entries.
  double depth(const Eigen::VectorXd& x) const;
};

/// The convex hull of the columns of points (d x n, d >= 2). Points spanning fewer than d
/// dimensions (fewer than d + 1 points, coplanar points, ...) are found by a rank test first
/// and give a hull with no facets and no volume, as does input qhull finds singular. Throws
/// Error for an empty or non-finite point set and when qhull fails for any other reason.
ConvexHull convexHull(const Eigen::MatrixXd& points);

}  // namespace apprentice::grasp
