#include "host/grasp/convex_hull.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/SVD>

#include <libqhull_r/qhull_ra.h>  // its headers declare themselves extern "C"

#include "common/error.h"

namespace apprentice::grasp {
namespace {

// Singular values of the centred points below this fraction of the largest count as zero:
// far above rounding in the coordinates, far below any real extent of a wrench set.
constexpr double kRankTolerance = 1e-9;

int affineRank(const Eigen::MatrixXd& points) {
  const Eigen::MatrixXd centred = points.colwise() - points.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const Eigen::VectorXd& s = svd.singularValues();
  if (s.size() == 0 || s(0) <= 0) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s(i) > kRankTolerance * s(0)) ++rank;
  return rank;
}

// What one qhull run gave: its exit code (qh_ERRnone when the hull is in `hull`) and the first
// line it wrote to its error stream.
struct QhullRun {
  int exit_code = qh_ERRnone;
  std::string message;
};

// Runs qhull with `options` on the points and, when it succeeds, fills the hull's facets and
// volume. qhull reports errors by longjmp back into qh_new_qhull, which turns them into its
// return code; nothing here runs between the setjmp and the longjmp, so no C++ frame is
// skipped. Its messages go to a memory stream instead of stderr.
QhullRun runQhull(const Eigen::MatrixXd& points, const char* options, ConvexHull& hull) {
  const int d = static_cast<int>(points.rows());
  const int n = static_cast<int>(points.cols());
  // Column-major d x n: every point's coordinates are contiguous, as qhull wants them.
  std::vector<coordT> coords(points.data(), points.data() + points.size());
  std::string command = std::string("qhull ") + options;

  char* text = nullptr;
  size_t text_size = 0;
  FILE* err = open_memstream(&text, &text_size);
  if (!err) throw Error("convex hull: cannot open a stream for qhull's messages");

  auto qh = std::make_unique<qhT>();
  qh_zero(qh.get(), err);
  QhullRun run;
  run.exit_code = qh_new_qhull(qh.get(), d, n, coords.data(), False, command.data(), nullptr, err);
  if (run.exit_code == qh_ERRnone) {
    hull.facets.clear();
    facetT* facet;
    qhT* const q = qh.get();
    for (facet = q->facet_list; facet && facet->next; facet = facet->next) {
      HullFacet f;
      f.normal = Eigen::Map<const Eigen::VectorXd>(facet->normal, d);
      f.offset = facet->offset;
      hull.facets.push_back(std::move(f));
    }
    hull.volume = q->totvol;
  }
  qh_freeqhull(qh.get(), !qh_ALL);
  int still_long = 0, total_long = 0;
  qh_memfreeshort(qh.get(), &still_long, &total_long);

  std::fclose(err);
  const std::string all(text ? text : "", text_size);
  std::free(text);
  run.message = all.substr(0, all.find('\n'));
  return run;
}

bool isPrecisionTrouble(int code) {
  return code == qh_ERRprec || code == qh_ERRsingular || code == qh_ERRtopology || code == qh_ERRwide;
}

}  // namespace

double ConvexHull::depth(const Eigen::VectorXd& x) const {
  if (!fullDimensional()) return -std::numeric_limits<double>::infinity();
  double depth = std::numeric_limits<double>::infinity();
  for (const HullFacet& f : facets) depth = std::min(depth, -(f.normal.dot(x) + f.offset));
  return depth;
}

ConvexHull convexHull(const Eigen::MatrixXd& points) {
  if (points.rows() < 2) throw Error("convex hull: points must have at least 2 dimensions, got " +
                                     std::to_string(points.rows()));
  if (points.cols() == 0) throw Error("convex hull: no points");
  if (!points.allFinite()) throw Error("convex hull: a point has a non-finite coordinate");

  ConvexHull hull;
  hull.dimension = static_cast<int>(points.rows());
  hull.affine_rank = affineRank(points);
  if (!hull.fullDimensional()) return hull;  // qhull would stop with "initial simplex is flat"

  // qhull's default: the exact hull, facets of coplanar points merged (a symmetric grasp has
  // many), so hyperplanes and volume are exact to rounding. FA: compute the volume. Should that
  // run into precision trouble, QJ joggles the input (by about 1e-11 relative, retried larger
  // if needed) so that every facet is a simplex; that shifts a volume by about 1e-10 relative,
  // far below the precision a grasp quality is read at.
  QhullRun run = runQhull(points, "FA", hull);
  if (isPrecisionTrouble(run.exit_code)) run = runQhull(points, "QJ FA", hull);
  if (run.exit_code == qh_ERRsingular) {
    // Flat to qhull's precision although the rank test passed it: no interior.
    hull.affine_rank = hull.dimension - 1;
    hull.facets.clear();
    hull.volume = 0;
    return hull;
  }
  if (run.exit_code != qh_ERRnone)
    throw Error("convex hull of " + std::to_string(points.cols()) + " points in " +
                std::to_string(points.rows()) + " dimensions: qhull failed (code " +
                std::to_string(run.exit_code) + "): " + run.message);
  return hull;
}

}  // namespace apprentice::grasp
