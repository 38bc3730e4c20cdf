// The robot hands of the grasp mapping study (thesis 4.1.3): forward kinematics against the
// published dimensions, the fingertip fit, and the spread limits that prevent finger lock
// (figs. 4.7, 4.8).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "common/error.h"
#include "host/grasp/robot_hand_kinematics.h"

namespace apprentice::grasp {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::VectorXd randomInMappingRange(const RobotHandModel& h, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(h.dofCount());
  for (int i = 0; i < h.dofCount(); ++i) {
    const HandDof& d = h.dofs[static_cast<size_t>(i)];
    q(i) = d.mapping_fixed ? d.fixed_rad : d.mapping_min_rad + u(rng) * (d.mapping_max_rad - d.mapping_min_rad);
  }
  return q;
}

TEST(RobotHandKinematics, HandsHaveTheThesisDegreesOfFreedom) {
  EXPECT_EQ(barrettHand().dofCount(), 4);
  EXPECT_EQ(barrettHand().mappedDofs().size(), 3u);  // the spread is held (4.1.3.1)
  EXPECT_EQ(barrettHand().fingers.size(), 3u);
  EXPECT_EQ(dlrHand().dofCount(), 12);
  EXPECT_EQ(dlrHand().fingers.size(), 4u);
  EXPECT_EQ(robonautHand().dofCount(), 14);
  EXPECT_EQ(robonautHand().fingers.size(), 5u);
  for (const auto& name : robotHandNames()) {
    const RobotHandModel h = robotHand(name);
    EXPECT_EQ(h.name, name);
    for (const HandDof& d : h.dofs) {
      EXPECT_LT(d.min_rad, d.max_rad) << name << " " << d.name;
      EXPECT_GE(d.mapping_min_rad, d.min_rad) << name << " " << d.name;
      EXPECT_LE(d.mapping_max_rad, d.max_rad) << name << " " << d.name;
    }
  }
}

TEST(RobotHandKinematics, UnknownHandIsAnErrorNamingIt) {
  try {
    robotHand("shadow");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("'shadow'"), std::string::npos) << w;
    EXPECT_NE(w.find("barrett, dlr, robonaut"), std::string::npos) << w;
  }
}

TEST(RobotHandKinematics, BarrettFingertipsFollowTheBH8Dimensions) {
  const RobotHandModel h = barrettHand();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  // Finger 3 stretched flat: inner link 70 mm out along +y from its joint at y = 50 mm, outer link
  // 50 mm bent 42 deg towards the palm side (-z).
  const Eigen::Vector3d f3 = h.fingertip(h.finger("f3"), q);
  EXPECT_NEAR(f3.x(), 0.0, 1e-12);
  EXPECT_NEAR(f3.y(), 0.050 + 0.070 + 0.050 * std::cos(42 * kDeg), 1e-12);
  EXPECT_NEAR(f3.z(), -0.050 * std::sin(42 * kDeg), 1e-12);
  // Closed to 90 deg: the inner link stands up, the outer one turns another 30 + 42 deg inwards.
  q(3) = 90 * kDeg;
  const Eigen::Vector3d up = h.fingertip(h.finger("f3"), q);
  EXPECT_NEAR(up.y(), 0.050 - 0.050 * std::sin(72 * kDeg), 1e-12);
  EXPECT_NEAR(up.z(), -0.070 - 0.050 * std::cos(72 * kDeg), 1e-12);
  // Fingers 1 and 2 stand opposite finger 3 at spread 0 and face each other at 90 deg.
  const auto f1 = h.linkPoints(h.finger("f1"), Eigen::VectorXd::Zero(4));
  EXPECT_NEAR((f1.front() - Eigen::Vector3d(0.025, -0.050, 0)).norm(), 0.0, 1e-12);
  q.setZero();
  q(0) = 90 * kDeg;
  EXPECT_NEAR((h.linkPoints(h.finger("f1"), q).front() - Eigen::Vector3d(0.075, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((h.linkPoints(h.finger("f2"), q).front() - Eigen::Vector3d(-0.075, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_GT(h.fingertip(h.finger("f1"), q).x(), 0.075);  // stretched outwards
}

TEST(RobotHandKinematics, ClosingAFingerBringsItsTipTowardsThePalmSide) {
  for (const auto& name : robotHandNames()) {
    const RobotHandModel h = robotHand(name);
    for (size_t f = 0; f < h.fingers.size(); ++f) {
      const Eigen::Vector3d open = h.fingertip(static_cast<int>(f), h.openPosture());
      const Eigen::Vector3d closed = h.fingertip(static_cast<int>(f), h.closedPosture());
      const Eigen::Vector3d base = h.linkPoints(static_cast<int>(f), h.openPosture()).front();
      EXPECT_LT((closed - base).norm(), 0.8 * (open - base).norm()) << name << " " << h.fingers[f].name;
    }
  }
}

// Exact from the truth; from a start 0.2 rad off, the fit's pull towards its start (3 mm per
// radian on flexions, 20 mm on abductions) costs a few millimetres at most.
TEST(RobotHandKinematics, FitRecoversReachableFingertips) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> off(-0.2, 0.2);
  for (const auto& name : robotHandNames()) {
    const RobotHandModel h = robotHand(name);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd truth = randomInMappingRange(h, rng);
      std::vector<FingertipTarget> targets;
      for (size_t f = 0; f < h.fingers.size(); ++f)
        targets.push_back({static_cast<int>(f), h.fingertip(static_cast<int>(f), truth)});
      Eigen::VectorXd start = truth;
      for (int i = 0; i < start.size(); ++i) start(i) += off(rng);
      const Eigen::VectorXd q = fitFingertips(h, targets, start);
      const Eigen::VectorXd far = fitFingertips(h, targets, h.openPosture());
      double worst = 0;
      for (const auto& t : targets) {
        worst = std::max(worst, (h.fingertip(t.finger, q) - t.position_m).norm());
        // The start at the truth: exact.
        EXPECT_LT((h.fingertip(t.finger, fitFingertips(h, targets, truth)) - t.position_m).norm(), 1e-9) << name;
      }
      EXPECT_LT(worst, 3e-3) << name << " trial " << trial;
      if (name == "barrett") {
        EXPECT_LT((q - truth).cwiseAbs().maxCoeff(), 0.02) << "trial " << trial;
        EXPECT_LT((far - truth).cwiseAbs().maxCoeff(), 0.05) << "trial " << trial;
      }
    }
  }
}

TEST(RobotHandKinematics, FitStaysInsideTheMappingRangesAndHoldsFixedJoints) {
  for (const auto& name : robotHandNames()) {
    const RobotHandModel h = robotHand(name);
    std::vector<FingertipTarget> targets;
    // Unreachable targets far to the side and behind the palm.
    for (size_t f = 0; f < h.fingers.size(); ++f) targets.push_back({static_cast<int>(f), Eigen::Vector3d(-0.3, 0.4, 0.5)});
    Eigen::VectorXd start = h.openPosture();
    start(0) += 0.3;  // a start off the fixed value is put back
    const Eigen::VectorXd q = fitFingertips(h, targets, start);
    for (int i = 0; i < h.dofCount(); ++i) {
      const HandDof& d = h.dofs[static_cast<size_t>(i)];
      if (d.mapping_fixed) {
        EXPECT_EQ(q(i), d.fixed_rad) << name << " " << d.name;
      } else {
        EXPECT_GE(q(i), d.mapping_min_rad - 1e-12) << name << " " << d.name;
        EXPECT_LE(q(i), d.mapping_max_rad + 1e-12) << name << " " << d.name;
      }
    }
  }
}

// Figs. 4.7, 4.8: with the whole abduction range two neighbouring fingers can run into each
// other (one locks the other); inside the mapping's spread limits they keep apart, whatever
// the flexions.
TEST(RobotHandKinematics, SpreadLimitsPreventFingerLock) {
  struct Case {
    std::string hand;
    std::vector<std::pair<std::string, std::string>> neighbours;
    double finger_width_m;
  };
  const Case cases[] = {{"dlr", {{"index", "middle"}, {"middle", "ring"}}, 0.020},
                        {"robonaut", {{"index", "middle"}}, 0.018}};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const Case& c : cases) {
    const RobotHandModel h = robotHand(c.hand);
    for (const auto& [a, b] : c.neighbours) {
      const int fa = h.finger(a), fb = h.finger(b);
      double full_min = 1e9, mapped_min = 1e9;
      for (int trial = 0; trial < 4000; ++trial) {
        Eigen::VectorXd full(h.dofCount()), mapped(h.dofCount());
        for (int i = 0; i < h.dofCount(); ++i) {
          const HandDof& d = h.dofs[static_cast<size_t>(i)];
          // Extremes are where locks happen: pick a limit half of the time.
          const double s = u(rng) < 0.5 ? (u(rng) < 0.5 ? 0.0 : 1.0) : u(rng);
          full(i) = d.min_rad + s * (d.max_rad - d.min_rad);
          mapped(i) = d.mapping_min_rad + s * (d.mapping_max_rad - d.mapping_min_rad);
        }
        full_min = std::min(full_min, fingerDistance(h, fa, fb, full));
        mapped_min = std::min(mapped_min, fingerDistance(h, fa, fb, mapped));
      }
      EXPECT_LT(full_min, c.finger_width_m) << c.hand << " " << a << "-" << b << ": no lock in the full range";
      EXPECT_GT(mapped_min, c.finger_width_m) << c.hand << " " << a << "-" << b << ": lock inside the mapping limits";
    }
  }
}

}  // namespace
}  // namespace apprentice::grasp
