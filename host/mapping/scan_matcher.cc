#include "host/mapping/scan_matcher.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "host/mapping/laser_scan.h"

namespace apprentice::mapping {
namespace {

double prior(const Pose2& p, const Pose2& pred, const MatchParams& m) {
  const double dx = p.x_m - pred.x_m, dy = p.y_m - pred.y_m;
  const double dt = wrapToPi_rad(p.theta_rad - pred.theta_rad);
  return m.prior_weight * ((dx * dx + dy * dy) / (m.prior_sigma_xy_m * m.prior_sigma_xy_m) +
                           dt * dt / (m.prior_sigma_theta_rad * m.prior_sigma_theta_rad));
}

}  // namespace

double scoreAt(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& pts, const Pose2& pose) {
  if (pts.empty()) return 0;
  double s = 0;
  for (const auto& p : pts) s += field.at(transformPoint(pose, p));
  return s / static_cast<double>(pts.size());
}

MatchResult matchScan(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& pts,
                      const Pose2& pred, const MatchParams& m) {
  MatchResult best;
  best.pose = pred;
  best.points = static_cast<int>(pts.size());
  if (pts.empty() || field.empty()) return best;
  const double res = field.resolution_m();
  const int nxy = static_cast<int>(std::ceil(m.window_xy_m / res));
  const int nth = static_cast<int>(std::ceil(m.window_theta_rad / m.step_theta_rad));
  const double n = static_cast<double>(pts.size());
  double best_total = -1e300;
  std::vector<Eigen::Vector2i> cells(pts.size());
  std::vector<Eigen::Vector2d> world(pts.size());
  std::vector<float> sums(static_cast<size_t>((2 * nxy + 1) * (2 * nxy + 1)));
  for (int t = -nth; t <= nth; ++t) {
    Pose2 rotated = pred;
    rotated.theta_rad = wrapToPi_rad(pred.theta_rad + t * m.step_theta_rad);
    for (size_t k = 0; k < pts.size(); ++k) {
      const Eigen::Vector2d w = transformPoint(rotated, pts[k]);
      world[k] = w;
      cells[k] = {static_cast<int>(std::floor((w.x() - field.origin_m().x()) / res)),
                  static_cast<int>(std::floor((w.y() - field.origin_m().y()) / res))};
    }
    for (int dy = -nxy; dy <= nxy; ++dy)
      for (int dx = -nxy; dx <= nxy; ++dx) {
        double s = 0;
        const Eigen::Vector2d shift(dx * res, dy * res);
        for (size_t k = 0; k < cells.size(); ++k)
          s += field.atCell(cells[k].x() + dx, cells[k].y() + dy, world[k] + shift);
        Pose2 p = rotated;
        p.x_m += dx * res;
        p.y_m += dy * res;
        const double total = s / n - prior(p, pred, m);
        if (total > best_total) best_total = total, best.pose = p;
      }
  }
  // Pattern search on the exact field, halving the steps.
  double sx = res / 2, st = m.step_theta_rad / 2;
  double cur = scoreAt(field, pts, best.pose) - prior(best.pose, pred, m);
  for (int it = 0; it < m.refine_iterations; ++it) {
    bool improved = true;
    for (int guard = 0; improved && guard < 10; ++guard) {
      improved = false;
      const double steps[6][3] = {{sx, 0, 0}, {-sx, 0, 0}, {0, sx, 0}, {0, -sx, 0}, {0, 0, st}, {0, 0, -st}};
      for (const auto& d : steps) {
        Pose2 p{best.pose.x_m + d[0], best.pose.y_m + d[1], wrapToPi_rad(best.pose.theta_rad + d[2])};
        const double v = scoreAt(field, pts, p) - prior(p, pred, m);
        if (v > cur) cur = v, best.pose = p, improved = true;
      }
    }
    sx /= 2;
    st /= 2;
  }
  // Where the scan cannot fix the position along some direction (both walls of a corridor and
  // nothing across it), the score is flat along it and the match would slide: keep the
  // prediction along such directions. The curvature of the score round the best pose, from
  // finite differences, says which directions are fixed.
  if (m.min_curvature > 0) {
    const double h = m.curvature_step_m;
    const Pose2& b = best.pose;
    auto at = [&](double dx, double dy) { return scoreAt(field, pts, {b.x_m + dx, b.y_m + dy, b.theta_rad}); };
    const double f0 = scoreAt(field, pts, b);
    const double fxx = (2 * f0 - at(h, 0) - at(-h, 0)) / (h * h);
    const double fyy = (2 * f0 - at(0, h) - at(0, -h)) / (h * h);
    const double fxy = -(at(h, h) - at(h, -h) - at(-h, h) + at(-h, -h)) / (4 * h * h);
    Eigen::Matrix2d curvature;
    curvature << fxx, fxy, fxy, fyy;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(curvature);
    const Eigen::Vector2d correction(b.x_m - pred.x_m, b.y_m - pred.y_m);
    Eigen::Vector2d kept = Eigen::Vector2d::Zero();
    best.degenerate_directions = 0;
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d v = eig.eigenvectors().col(i);
      if (eig.eigenvalues()(i) >= m.min_curvature) kept += v.dot(correction) * v;
      else ++best.degenerate_directions;
    }
    if (best.degenerate_directions > 0) {
      best.pose.x_m = pred.x_m + kept.x();
      best.pose.y_m = pred.y_m + kept.y();
    }
  }
  best.score = scoreAt(field, pts, best.pose);
  return best;
}

}  // namespace apprentice::mapping
