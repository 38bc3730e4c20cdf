#include "host/grasp/robot_hand_kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace apprentice::grasp {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kMm = 1e-3;

HandDof dof(const std::string& name, double min_deg, double max_deg, double map_min_deg, double map_max_deg,
            double open_deg, double closed_deg) {
  HandDof d;
  d.name = name;
  d.min_rad = min_deg * kDeg;
  d.max_rad = max_deg * kDeg;
  d.mapping_min_rad = map_min_deg * kDeg;
  d.mapping_max_rad = map_max_deg * kDeg;
  d.open_rad = open_deg * kDeg;
  d.closed_rad = closed_deg * kDeg;
  return d;
}

FingerLink link(double length_mm, int dof, double ratio = 1, double offset_deg = 0) {
  return FingerLink{length_mm * kMm, dof, ratio, offset_deg * kDeg};
}

Eigen::Vector3d mm(double x, double y, double z) { return Eigen::Vector3d(x, y, z) * kMm; }

// A finger whose straight direction is `extension` turned by splay_deg about the palm's z axis.
RobotFinger finger(const std::string& name, const Eigen::Vector3d& base_m, double splay_deg, int turn_dof,
                   std::vector<FingerLink> links) {
  RobotFinger f;
  f.name = name;
  f.base_m = base_m;
  f.extension = Eigen::AngleAxisd(splay_deg * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX();
  f.dorsal = Eigen::Vector3d::UnitZ();
  f.turn_dof = turn_dof;
  f.turn_pivot_m = base_m;
  f.links = std::move(links);
  return f;
}

// The minimum distance between segments [p0, p1] and [q0, q1] (Ericson, Real-Time Collision
// Detection, 5.1.9).
double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                       const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-18 && e <= 1e-18) return r.norm();
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + d1 * s) - (q0 + d2 * t)).norm();
}

}  // namespace

std::vector<Eigen::Vector3d> RobotHandModel::linkPoints(int f, const Eigen::VectorXd& q) const {
  if (f < 0 || f >= static_cast<int>(fingers.size()))
    throw Error(name + " hand: no finger " + std::to_string(f));
  if (q.size() != dofCount())
    throw Error(name + " hand: " + std::to_string(q.size()) + " joint values for " + std::to_string(dofCount()) +
                " joints");
  const RobotFinger& fg = fingers[static_cast<size_t>(f)];
  Eigen::Vector3d base = fg.base_m, ext = fg.extension;
  if (fg.turn_dof >= 0) {
    const Eigen::AngleAxisd turn(fg.turn_sign * q(fg.turn_dof), fg.dorsal);
    base = fg.turn_pivot_m + turn * (fg.base_m - fg.turn_pivot_m);
    ext = turn * fg.extension;
  }
  const Eigen::Vector3d curl = -fg.dorsal;  // fingers close away from their back
  std::vector<Eigen::Vector3d> points{base};
  double phi = 0;
  Eigen::Vector3d p = base;
  for (const FingerLink& l : fg.links) {
    phi += l.offset_rad + (l.dof >= 0 ? l.ratio * q(l.dof) : 0.0);
    p += l.length_m * (std::cos(phi) * ext + std::sin(phi) * curl);
    points.push_back(p);
  }
  return points;
}

Eigen::Vector3d RobotHandModel::fingertip(int f, const Eigen::VectorXd& q) const { return linkPoints(f, q).back(); }

int RobotHandModel::finger(const std::string& n) const {
  for (size_t i = 0; i < fingers.size(); ++i)
    if (fingers[i].name == n) return static_cast<int>(i);
  throw Error(name + " hand has no finger '" + n + "'");
}

Eigen::VectorXd RobotHandModel::openPosture() const {
  Eigen::VectorXd q(dofCount());
  for (int i = 0; i < dofCount(); ++i) {
    const HandDof& d = dofs[static_cast<size_t>(i)];
    q(i) = d.mapping_fixed ? d.fixed_rad : d.open_rad;
  }
  return q;
}

Eigen::VectorXd RobotHandModel::closedPosture() const {
  Eigen::VectorXd q(dofCount());
  for (int i = 0; i < dofCount(); ++i) {
    const HandDof& d = dofs[static_cast<size_t>(i)];
    q(i) = d.mapping_fixed ? d.fixed_rad : d.closed_rad;
  }
  return q;
}

std::vector<int> RobotHandModel::mappedDofs() const {
  std::vector<int> m;
  for (int i = 0; i < dofCount(); ++i)
    if (!dofs[static_cast<size_t>(i)].mapping_fixed) m.push_back(i);
  return m;
}

// Barrett BH8 (Barrett Technology's BH8 kinematics: Aw = 25 mm, A1 = 50 mm, A2 = 70 mm,
// A3 = 50 mm, distal offset Phi3 = 42 deg, spread 0-180 deg, inner link 0-140 deg, the outer
// link driven at 1/3 of the inner one). Palm frame: z the palm's back (the fingers rise and
// close on the -z side), finger 3 at y = +50 mm, the spread pivots of fingers 1 and 2 at
// x = +-25 mm; at spread 0 fingers 1 and 2 stand side by side opposite finger 3. A closing
// angle of 0 is a finger stretched out flat in the palm plane.
RobotHandModel barrettHand() {
  RobotHandModel h;
  h.name = "barrett";
  HandDof spread = dof("spread", 0, 180, 0, 180, 0, 0);
  spread.mapping_fixed = true;  // 4.1.3.1: the spread is held, the three closing angles mapped
  spread.fixed_rad = 0;
  h.dofs = {spread, dof("f1_close", 0, 140, 0, 140, 0, 140), dof("f2_close", 0, 140, 0, 140, 0, 140),
            dof("f3_close", 0, 140, 0, 140, 0, 140)};
  const std::vector<FingerLink> f1 = {link(70, 1), link(50, 1, 1.0 / 3.0, 42)};
  const std::vector<FingerLink> f2 = {link(70, 2), link(50, 2, 1.0 / 3.0, 42)};
  const std::vector<FingerLink> f3 = {link(70, 3), link(50, 3, 1.0 / 3.0, 42)};
  for (int k = 0; k < 2; ++k) {
    RobotFinger f;
    f.name = k == 0 ? "f1" : "f2";
    const double side = k == 0 ? 1.0 : -1.0;
    f.turn_pivot_m = mm(25 * side, 0, 0);
    f.base_m = f.turn_pivot_m + mm(0, -50, 0);  // A1 from the spread axis
    f.extension = -Eigen::Vector3d::UnitY();
    f.dorsal = Eigen::Vector3d::UnitZ();
    f.turn_dof = 0;
    f.turn_sign = side;  // spread turns fingers 1 and 2 apart, about the palm's normal
    f.links = k == 0 ? f1 : f2;
    h.fingers.push_back(f);
  }
  RobotFinger f;
  f.name = "f3";
  f.base_m = mm(0, 50, 0);
  f.extension = Eigen::Vector3d::UnitY();
  f.dorsal = Eigen::Vector3d::UnitZ();
  f.links = f3;
  h.fingers.push_back(f);
  return h;
}

// DLR hand II, after the GraspIt! model the thesis used (models/robots/DLR/DLR.xml): four
// identical fingers, proximal link 100.35 mm, medial 40 mm, the distal joint coupled to the
// medial one at 1.0476; abduction limits -30..30 (thumb, middle), -30..10 (index), -10..30
// (ring), base flexion -20..70, medial 0..100 deg. The distal link's length is not in the
// model's joint table (it is in the link's mesh): 30 mm here. Bases 39 mm apart, index and ring
// splayed 6 deg. Palm frame: x distal, y towards the thumb, z the back of the hand.
RobotHandModel dlrHand() {
  RobotHandModel h;
  h.name = "dlr";
  // Mapping limits on abduction (figs. 4.7, 4.8): +-4 deg for the fingers, +-10 for the thumb.
  const char* names[] = {"thumb", "index", "middle", "ring"};
  const double abd[4][2] = {{-30, 30}, {-30, 10}, {-30, 30}, {-10, 30}};
  const double map_abd[4] = {10, 4, 4, 4};
  for (int i = 0; i < 4; ++i) {
    const std::string n = names[i];
    h.dofs.push_back(dof(n + "_abduction", abd[i][0], abd[i][1], -map_abd[i], map_abd[i], 0, 0));
    h.dofs.push_back(dof(n + "_proximal", -20, 70, -20, 70, 0, 70));
    h.dofs.push_back(dof(n + "_medial", 0, 100, 0, 100, 0, 100));
  }
  auto links = [](int first) {
    return std::vector<FingerLink>{link(100.35, first + 1), link(40, first + 2), link(30, first + 2, 1.047619)};
  };
  // The thumb module sits on the radial side of the palm, pointing distally and radially,
  // curling across the palm towards the fingers.
  RobotFinger thumb;
  thumb.name = "thumb";
  thumb.base_m = mm(20, 45, -40);
  thumb.extension = Eigen::Vector3d(0.6, 0.8, 0.0).normalized();
  thumb.dorsal = Eigen::Vector3d(0.55, -0.41, 0.73).normalized();
  thumb.dorsal = (thumb.dorsal - thumb.dorsal.dot(thumb.extension) * thumb.extension).normalized();
  thumb.turn_dof = 0;
  thumb.turn_pivot_m = thumb.base_m;
  thumb.links = links(0);
  h.fingers.push_back(thumb);
  h.fingers.push_back(finger("index", mm(134.5, 39.07, 0), 6, 3, links(3)));
  h.fingers.push_back(finger("middle", mm(134.5, 0, 0), 0, 6, links(6)));
  h.fingers.push_back(finger("ring", mm(134.5, -39.07, 0), -6, 9, links(9)));
  return h;
}

// NASA Robonaut hand (Lovchik and Diftler 1999), 14 DoF after the GraspIt! model the thesis used
// (models/robots/Robonaut/Robonaut.xml): thumb roll -60..5, thumb flexions -30..85 and 0..75
// (proximal link 46.84 mm); index and middle yaw -20..10, proximal -10..85 (45.72 mm), medial
// 0..85 (26.67 mm) with the distal joint following it 1:1; a palm joint 0..30 cupping the ring
// (at half rate) and little metacarpals; ring and little proximal 0..85 (40.69 mm) and medial
// 0..85 (26.67 mm). Distal links (in the model's meshes, not its joint table): 20 mm, the
// thumb's 28 mm; the metacarpal the palm joint turns: 40 mm. Bases 25 mm apart as in the model.
// Palm frame: x distal, y towards the thumb, z the back of the hand.
RobotHandModel robonautHand() {
  RobotHandModel h;
  h.name = "robonaut";
  h.dofs = {dof("thumb_roll", -60, 5, -60, 5, 0, -40),
            dof("thumb_proximal", -30, 85, -30, 85, 0, 60),
            dof("thumb_distal", 0, 75, 0, 75, 0, 75),
            // Mapping limits on the index and middle yaw (fig. 4.8): +-1.5 deg, as the fingers are
            // about 18 mm thick on bases 24.6 mm apart.
            dof("index_yaw", -20, 10, -1.5, 1.5, 0, 0),
            dof("index_proximal", -10, 85, -10, 85, 0, 85),
            dof("index_medial", 0, 85, 0, 85, 0, 85),
            dof("middle_yaw", -20, 10, -1.5, 1.5, 0, 0),
            dof("middle_proximal", -10, 85, -10, 85, 0, 85),
            dof("middle_medial", 0, 85, 0, 85, 0, 85),
            dof("palm", 0, 30, 0, 30, 0, 30),
            dof("ring_proximal", 0, 85, 0, 85, 0, 85),
            dof("ring_medial", 0, 85, 0, 85, 0, 85),
            dof("little_proximal", 0, 85, 0, 85, 0, 85),
            dof("little_medial", 0, 85, 0, 85, 0, 85)};
  RobotFinger thumb;
  thumb.name = "thumb";
  thumb.base_m = mm(46.2, 26.5, -15);
  thumb.extension = Eigen::Vector3d(0.7, 0.7, -0.1).normalized();
  thumb.dorsal = Eigen::Vector3d(0.5, -0.5, 0.7);
  thumb.dorsal = (thumb.dorsal - thumb.dorsal.dot(thumb.extension) * thumb.extension).normalized();
  // The roll swings the thumb about its back axis through its base, across the palm.
  thumb.turn_dof = 0;
  thumb.turn_pivot_m = thumb.base_m;
  thumb.links = {link(6.35, -1), link(46.84, 1, 1, 8.9), link(28, 2)};
  h.fingers.push_back(thumb);
  h.fingers.push_back(finger("index", mm(87.9, 24.6, 0), 0, 3, {link(45.72, 4), link(26.67, 5), link(20, 5)}));
  h.fingers.push_back(finger("middle", mm(88.0, 0, 0), 0, 6, {link(45.72, 7), link(26.67, 8), link(20, 8)}));
  h.fingers.push_back(finger("ring", mm(83.0 - 40, -24.6, 0), -4, -1,
                             {link(40, 9, 0.5), link(40.69, 10), link(26.67, 11), link(20, 11)}));
  h.fingers.push_back(finger("little", mm(75.0 - 40, -49.2, 0), -8, -1,
                             {link(40, 9, 1.0), link(40.69, 12), link(26.67, 13), link(20, 13)}));
  return h;
}

const std::vector<std::string>& robotHandNames() {
  static const std::vector<std::string> names = {"barrett", "dlr", "robonaut"};
  return names;
}

RobotHandModel robotHand(const std::string& name) {
  if (name == "barrett") return barrettHand();
  if (name == "dlr") return dlrHand();
  if (name == "robonaut") return robonautHand();
  throw Error("unknown robot hand '" + name + "' (known: barrett, dlr, robonaut)");
}

Eigen::VectorXd fitFingertips(const RobotHandModel& hand, const std::vector<FingertipTarget>& targets,
                              const Eigen::VectorXd& start) {
  if (start.size() != hand.dofCount())
    throw Error(hand.name + " hand: fit start has " + std::to_string(start.size()) + " joint values, not " +
                std::to_string(hand.dofCount()));
  const std::vector<int> free = hand.mappedDofs();
  const int n = static_cast<int>(free.size()), m = 3 * static_cast<int>(targets.size());
  // A pull towards the start: 3 mm per radian on the flexions, small against a fingertip's
  // error but enough to make a redundant fit unique and to pick one of the nearly equal fits
  // of an unreachable target consistently; 20 mm per radian on the spread and abduction joints,
  // so that they follow a fingertip's sideways error smoothly instead of jumping between the
  // ends of their short mapping ranges.
  Eigen::VectorXd pull = Eigen::VectorXd::Constant(hand.dofCount(), 3e-3);
  for (const RobotFinger& f : hand.fingers)
    if (f.turn_dof >= 0) pull(f.turn_dof) = 2e-2;
  auto clampInto = [&](Eigen::VectorXd& q) {
    for (int i = 0; i < hand.dofCount(); ++i) {
      const HandDof& d = hand.dofs[static_cast<size_t>(i)];
      q(i) = d.mapping_fixed ? d.fixed_rad : std::clamp(q(i), d.mapping_min_rad, d.mapping_max_rad);
    }
  };
  Eigen::VectorXd q0 = start;
  clampInto(q0);
  auto residual = [&](const Eigen::VectorXd& q) {
    Eigen::VectorXd r(m + n);
    for (size_t t = 0; t < targets.size(); ++t)
      r.segment<3>(3 * static_cast<int>(t)) = hand.fingertip(targets[t].finger, q) - targets[t].position_m;
    for (int i = 0; i < n; ++i) {
      const int d = free[static_cast<size_t>(i)];
      r(m + i) = pull(d) * (q(d) - q0(d));
    }
    return r;
  };
  Eigen::VectorXd q = q0, r = residual(q);
  double cost = r.squaredNorm(), mu = 1e-6;
  for (int iter = 0; iter < 200; ++iter) {
    Eigen::MatrixXd J(m + n, n);
    for (int i = 0; i < n; ++i) {
      const double h = 1e-6;
      Eigen::VectorXd qp = q, qm = q;
      qp(free[static_cast<size_t>(i)]) += h;
      qm(free[static_cast<size_t>(i)]) -= h;
      J.col(i) = (residual(qp) - residual(qm)) / (2 * h);
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    // Active set: a joint at a bound whose descent direction leaves the range stays there this
    // step; the others take a Levenberg-Marquardt step on the reduced problem.
    std::vector<int> active;
    for (int i = 0; i < n; ++i) {
      const HandDof& d = hand.dofs[static_cast<size_t>(free[static_cast<size_t>(i)])];
      const double v = q(free[static_cast<size_t>(i)]);
      const bool at_min = v <= d.mapping_min_rad + 1e-12 && g(i) > 0;
      const bool at_max = v >= d.mapping_max_rad - 1e-12 && g(i) < 0;
      if (!at_min && !at_max) active.push_back(i);
    }
    if (active.empty()) break;
    const int k = static_cast<int>(active.size());
    Eigen::MatrixXd Jr(k, k);
    Eigen::VectorXd gr(k);
    for (int a = 0; a < k; ++a) {
      gr(a) = g(active[static_cast<size_t>(a)]);
      for (int b = 0; b < k; ++b) Jr(a, b) = JtJ(active[static_cast<size_t>(a)], active[static_cast<size_t>(b)]);
    }
    bool improved = false;
    for (int tries = 0; tries < 16 && !improved; ++tries) {
      Eigen::MatrixXd A = Jr;
      A.diagonal().array() += mu * (1.0 + Jr.diagonal().array());
      const Eigen::VectorXd step = A.ldlt().solve(-gr);
      Eigen::VectorXd qn = q;
      for (int a = 0; a < k; ++a) qn(free[static_cast<size_t>(active[static_cast<size_t>(a)])]) += step(a);
      clampInto(qn);
      const Eigen::VectorXd rn = residual(qn);
      const double cn = rn.squaredNorm();
      if (cn < cost) {
        const double moved = (qn - q).norm();
        q = qn;
        r = rn;
        improved = true;
        mu = std::max(mu * 0.3, 1e-12);
        if (cost - cn < 1e-18 || moved < 1e-11) {
          cost = cn;
          return q;
        }
        cost = cn;
      } else {
        mu *= 10;
      }
    }
    if (!improved) break;
  }
  return q;
}

double fingerDistance(const RobotHandModel& hand, int a, int b, const Eigen::VectorXd& q) {
  const auto pa = hand.linkPoints(a, q), pb = hand.linkPoints(b, q);
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < pa.size(); ++i)
    for (size_t j = 0; j + 1 < pb.size(); ++j) best = std::min(best, segmentDistance(pa[i], pa[i + 1], pb[j], pb[j + 1]));
  return best;
}

}  // namespace apprentice::grasp
