#include "sim/robot/contact_geometry.h"

#include <algorithm>
#include <cmath>

namespace apprentice::sim {

double Solid::boundingRadius_m() const {
  if (kind == Kind::kBox) return half_m.norm();
  return std::sqrt(half_m[0] * half_m[0] + half_m[2] * half_m[2]);
}

Penetration penetrate(const Solid& s, const SimTK::Vec3& p) {
  Penetration out;
  if (s.kind == Solid::Kind::kBox) {
    int best = -1;
    double best_depth = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double d = s.half_m[k] - std::abs(p[k]);
      if (d <= 0.0) return out;
      if (best < 0 || d < best_depth) {
        best = k;
        best_depth = d;
      }
    }
    SimTK::Vec3 n(0.0);
    n[best] = p[best] >= 0.0 ? 1.0 : -1.0;
    out.inside = true;
    out.depth_m = best_depth;
    out.normal = SimTK::UnitVec3(n);
    return out;
  }
  const double r = std::sqrt(p[0] * p[0] + p[1] * p[1]);
  const double d_side = s.half_m[0] - r;
  const double d_cap = s.half_m[2] - std::abs(p[2]);
  if (d_side <= 0.0 || d_cap <= 0.0) return out;
  out.inside = true;
  if (d_side < d_cap) {
    out.depth_m = d_side;
    out.normal = r > 1e-12 ? SimTK::UnitVec3(SimTK::Vec3(p[0], p[1], 0.0)) : SimTK::UnitVec3(1, 0, 0);
  } else {
    out.depth_m = d_cap;
    out.normal = SimTK::UnitVec3(0.0, 0.0, p[2] >= 0.0 ? 1.0 : -1.0);
  }
  return out;
}

std::vector<SimTK::Vec3> surfaceProbes(const Solid& s, int segments) {
  std::vector<SimTK::Vec3> pts;
  if (s.kind == Solid::Kind::kBox) {
    const SimTK::Vec3& h = s.half_m;
    // Corners and edge midpoints: every point with coordinates in {-h, 0, +h} and at most one 0.
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          const int zeros = (i == 0) + (j == 0) + (k == 0);
          if (zeros <= 1) pts.emplace_back(i * h[0], j * h[1], k * h[2]);
        }
    return pts;
  }
  const double r = s.half_m[0], hz = s.half_m[2];
  for (int side = -1; side <= 1; side += 2) {
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * SimTK::Pi * i / segments;
      pts.emplace_back(r * std::cos(a), r * std::sin(a), side * hz);
    }
    pts.emplace_back(0.0, 0.0, side * hz);
  }
  return pts;
}

std::vector<SimTK::Vec3> surfaceSamples(const Solid& s, int n) {
  std::vector<SimTK::Vec3> pts;
  n = std::max(n, 2);
  auto lerp = [n](double h, int i) { return -h + 2.0 * h * i / (n - 1); };
  if (s.kind == Solid::Kind::kBox) {
    const SimTK::Vec3& h = s.half_m;
    for (int axis = 0; axis < 3; ++axis) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int side = -1; side <= 1; side += 2)
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            SimTK::Vec3 p;
            p[axis] = side * h[axis];
            p[u] = lerp(h[u], i);
            p[v] = lerp(h[v], j);
            pts.push_back(p);
          }
    }
    return pts;
  }
  const double r = s.half_m[0], hz = s.half_m[2];
  const int around = 4 * n;
  for (int i = 0; i < around; ++i) {
    const double a = 2.0 * SimTK::Pi * i / around;
    for (int j = 0; j < n; ++j) pts.emplace_back(r * std::cos(a), r * std::sin(a), lerp(hz, j));
    for (int j = 1; j < n; ++j) {
      const double rr = r * j / (n - 1);
      pts.emplace_back(rr * std::cos(a), rr * std::sin(a), hz);
      pts.emplace_back(rr * std::cos(a), rr * std::sin(a), -hz);
    }
  }
  pts.emplace_back(0.0, 0.0, hz);
  pts.emplace_back(0.0, 0.0, -hz);
  return pts;
}

}  // namespace apprentice::sim
