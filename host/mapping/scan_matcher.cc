#include "host/mapping/scan_matcher.h"

#include <cmath>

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
  for (const auto& p : pts) s += field.interpolated(transformPoint(pose, p));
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
  std::vector<float> sums(static_cast<size_t>((2 * nxy + 1) * (2 * nxy + 1)));
  for (int t = -nth; t <= nth; ++t) {
    Pose2 rotated = pred;
    rotated.theta_rad = wrapToPi_rad(pred.theta_rad + t * m.step_theta_rad);
    for (size_t k = 0; k < pts.size(); ++k) {
      const Eigen::Vector2d w = transformPoint(rotated, pts[k]);
      cells[k] = {static_cast<int>(std::floor((w.x() - field.origin_m().x()) / res)),
                  static_cast<int>(std::floor((w.y() - field.origin_m().y()) / res))};
    }
    for (int dy = -nxy; dy <= nxy; ++dy)
      for (int dx = -nxy; dx <= nxy; ++dx) {
        float s = 0;
        for (const auto& c : cells) s += field.cell(c.x() + dx, c.y() + dy);
        Pose2 p = rotated;
        p.x_m += dx * res;
        p.y_m += dy * res;
        const double total = s / n - prior(p, pred, m);
        if (total > best_total) best_total = total, best.pose = p;
      }
  }
  // Pattern search on the bilinear field, halving the steps.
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
  best.score = scoreAt(field, pts, best.pose);
  return best;
}

}  // namespace apprentice::mapping
