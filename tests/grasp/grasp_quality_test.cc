// Grasp quality (thesis 4.4.4.1): the reference grasp of three contacts on a sphere's equator,
// the degenerate grasps that are not force closure, invariances of epsilon-L1, the contacts
// file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/error.h"
#include "host/grasp/grasp_quality.h"

namespace apprentice::grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;

// n contacts evenly spaced on the equator of a sphere of radius r (the first on +x), normals
// to the centre; the torque radius is the sphere's.
GraspContacts equatorGrasp(int n, double r) {
  GraspContacts g;
  g.torque_radius_m = r;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    const Eigen::Vector3d u(std::cos(a), std::sin(a), 0);
    g.contacts.push_back({r * u, -u, std::nullopt});
  }
  return g;
}

FrictionCone cone(double mu, int edges = 8) { return FrictionCone{mu, edges}; }

// ---- the references ----------------------------------------------------------------------

TEST(GraspQuality, ThreeContactsOnTheEquatorReproduceTheReferenceEpsilons) {
  const struct {
    double mu, epsilon;
  } refs[] = {{0.3, 0.1622}, {0.5, 0.2759}, {1.0, 0.5547}};
  for (const auto& ref : refs) {
    const GraspQuality q = graspQuality(equatorGrasp(3, 0.04), cone(ref.mu, 8));
    EXPECT_TRUE(q.force_closure) << "mu " << ref.mu;
    EXPECT_NEAR(q.epsilon_l1, ref.epsilon, 1e-3) << "mu " << ref.mu;
    EXPECT_GT(q.volume_l1, 0) << "mu " << ref.mu;
    EXPECT_EQ(q.wrench_space_dimension, 6);
  }
}

TEST(GraspQuality, TheReferenceDoesNotDependOnTheSphereRadius) {
  // Torques divided by r: the same grasp scaled is the same grasp.
  const GraspQuality small = graspQuality(equatorGrasp(3, 0.01), cone(0.5));
  const GraspQuality large = graspQuality(equatorGrasp(3, 2.0), cone(0.5));
  EXPECT_NEAR(small.epsilon_l1, large.epsilon_l1, 1e-9);
  EXPECT_NEAR(small.volume_l1, large.volume_l1, 1e-9 * large.volume_l1);
}

// ---- degenerate grasps: not force closure, no crash --------------------------------------

TEST(GraspQuality, TwoAntipodalContactsAreNotForceClosure) {
  // The torque about the line through both contacts cannot be resisted by point contacts.
  for (double mu : {0.0, 0.5, 1.0, 5.0}) {
    const GraspQuality q = graspQuality(equatorGrasp(2, 0.05), cone(mu));
    EXPECT_FALSE(q.force_closure) << "mu " << mu;
    EXPECT_EQ(q.epsilon_l1, 0) << "mu " << mu;
    EXPECT_EQ(q.volume_l1, 0) << "mu " << mu;
    EXPECT_LT(q.wrench_space_dimension, 6) << "mu " << mu;
  }
}

TEST(GraspQuality, OneContactIsNotForceClosure) {
  for (int edges : {3, 8, 32}) {
    const GraspQuality q = graspQuality(equatorGrasp(1, 0.05), cone(0.5, edges));
    EXPECT_FALSE(q.force_closure);
    EXPECT_EQ(q.epsilon_l1, 0);
    EXPECT_EQ(q.volume_l1, 0);
    EXPECT_EQ(q.wrench_space_dimension, 2);  // the cone's cross-section: a polygon
  }
}

TEST(GraspQuality, FrictionlessCoplanarContactsSpanThreeDimensions) {
  // Forces in the plane and torques about its normal only: the wrench set is coplanar.
  const GraspQuality q = graspQuality(equatorGrasp(6, 0.05), cone(0.0));
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.epsilon_l1, 0);
  EXPECT_EQ(q.volume_l1, 0);
  EXPECT_LE(q.wrench_space_dimension, 3);
}

TEST(GraspQuality, ContactsAtOnePointAreNotForceClosure) {
  GraspContacts g;
  g.torque_radius_m = 0.05;
  for (int i = 0; i < 4; ++i)
    g.contacts.push_back({Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d(-1, 0.1 * i, 0), std::nullopt});
  const GraspQuality q = graspQuality(g, cone(0.5));
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.epsilon_l1, 0);
}

TEST(GraspQuality, AFullDimensionalHullThatMissesTheOriginIsNotForceClosure) {
  // Three contacts on one hemisphere push the object one way: the wrench space has a volume
  // but the origin lies outside it.
  GraspContacts g;
  g.torque_radius_m = 0.05;
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * kPi * i / 3;
    const Eigen::Vector3d u = Eigen::Vector3d(std::cos(a), std::sin(a), 2).normalized();
    g.contacts.push_back({0.05 * u, -u, std::nullopt});
  }
  const GraspQuality q = graspQuality(g, cone(0.3));
  EXPECT_EQ(q.wrench_space_dimension, 6);
  EXPECT_GT(q.volume_l1, 0);
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.epsilon_l1, 0);
}

// ---- invariances ---------------------------------------------------------------------------

// A grasp of five contacts in general position on a box-like object.
GraspContacts irregularGrasp() {
  GraspContacts g;
  g.torque_radius_m = 0.06;
  g.contacts = {
      {Eigen::Vector3d(0.04, 0.01, 0.00), Eigen::Vector3d(-1, 0.1, 0.05), std::nullopt},
      {Eigen::Vector3d(-0.04, 0.02, 0.01), Eigen::Vector3d(1, -0.05, 0), std::nullopt},
      {Eigen::Vector3d(0.00, -0.03, 0.02), Eigen::Vector3d(0.1, 1, -0.2), std::nullopt},
      {Eigen::Vector3d(0.01, 0.03, -0.01), Eigen::Vector3d(0, -1, 0.1), std::nullopt},
      {Eigen::Vector3d(-0.01, 0.00, 0.03), Eigen::Vector3d(0.05, 0.1, -1), std::nullopt},
  };
  return g;
}

TEST(GraspQuality, EpsilonDoesNotDependOnTheContactOrder) {
  GraspContacts g = irregularGrasp();
  const GraspQuality ref = graspQuality(g, cone(0.5));
  ASSERT_TRUE(ref.force_closure);
  std::vector<size_t> order(g.contacts.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  int permutations = 0;
  const std::vector<PointContact> base = g.contacts;
  do {
    for (size_t i = 0; i < order.size(); ++i) g.contacts[i] = base[order[i]];
    const GraspQuality q = graspQuality(g, cone(0.5));
    EXPECT_TRUE(q.force_closure);
    EXPECT_NEAR(q.epsilon_l1, ref.epsilon_l1, 1e-9);
    EXPECT_NEAR(q.volume_l1, ref.volume_l1, 1e-9 * ref.volume_l1);
    ++permutations;
  } while (std::next_permutation(order.begin(), order.end()) && permutations < 30);
}

// g moved by the rigid motion (R, t), its centre with it. With move_tangents the first cone
// edge of every contact is the moved image of the original's, so the linearized cones move
// with the grasp exactly.
GraspContacts moved(const GraspContacts& g, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                    bool move_tangents) {
  GraspContacts m = g;
  m.center_m = R * g.center_m + t;
  for (size_t i = 0; i < g.contacts.size(); ++i) {
    m.contacts[i].position_m = R * g.contacts[i].position_m + t;
    m.contacts[i].normal = R * g.contacts[i].normal;
    if (move_tangents) m.contacts[i].tangent = R * firstConeEdgeTangent(g.contacts[i]);
  }
  return m;
}

TEST(GraspQuality, EpsilonIsInvariantToARigidMotionOfTheWholeGrasp) {
  const GraspContacts g = irregularGrasp();
  const GraspQuality ref = graspQuality(g, cone(0.5));
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()) *
       Eigen::AngleAxisd(-1.9, Eigen::Vector3d(0, 1, -1).normalized())).toRotationMatrix();
  const GraspQuality q = graspQuality(moved(g, R, Eigen::Vector3d(0.3, -1.2, 0.5), true), cone(0.5));
  EXPECT_TRUE(q.force_closure);
  EXPECT_NEAR(q.epsilon_l1, ref.epsilon_l1, 1e-9);
  EXPECT_NEAR(q.volume_l1, ref.volume_l1, 1e-9 * ref.volume_l1);
}

TEST(GraspQuality, WithTheDefaultTangentsARotationChangesEpsilonOnlyByTheLinearization) {
  // The default first edge is chosen from the normal alone, so a rotation turns each
  // linearized cone about its normal; the change shrinks as the cone gets more edges.
  const GraspContacts g = irregularGrasp();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(3, -1, 2).normalized()).toRotationMatrix();
  const GraspContacts m = moved(g, R, Eigen::Vector3d::Zero(), false);
  auto change = [&](int edges) {
    return std::abs(graspQuality(m, cone(0.5, edges)).epsilon_l1 - graspQuality(g, cone(0.5, edges)).epsilon_l1);
  };
  const double change8 = change(8), change24 = change(24);
  std::printf("epsilon change by the rotation: %.2g with 8 edges, %.2g with 24\n", change8, change24);
  EXPECT_LT(change8, 0.01);
  EXPECT_LT(change24, 1e-3);
}

TEST(GraspQuality, TheEquatorGraspIsInvariantToRotationsAboutItsAxis) {
  // Turning the grasp about z keeps every default tangent in the plane: the same cones.
  const GraspContacts g = equatorGrasp(3, 0.04);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.37, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(graspQuality(moved(g, R, Eigen::Vector3d::Zero(), false), cone(0.5)).epsilon_l1,
              graspQuality(g, cone(0.5)).epsilon_l1, 1e-9);
}

// ---- monotonicity --------------------------------------------------------------------------

TEST(GraspQuality, VolumeAndEpsilonGrowWithFriction) {
  double last_volume = 0, last_epsilon = 0;
  for (double mu : {0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5}) {
    const GraspQuality q = graspQuality(equatorGrasp(3, 0.04), cone(mu));
    EXPECT_GT(q.volume_l1, last_volume) << "mu " << mu;
    EXPECT_GT(q.epsilon_l1, last_epsilon) << "mu " << mu;
    last_volume = q.volume_l1;
    last_epsilon = q.epsilon_l1;
  }
  const GraspQuality a = graspQuality(irregularGrasp(), cone(0.3));
  const GraspQuality b = graspQuality(irregularGrasp(), cone(0.6));
  EXPECT_GT(b.volume_l1, a.volume_l1);
}

// ---- the edge wrenches ---------------------------------------------------------------------

TEST(GraspQuality, EdgeForcesHaveAUnitNormalComponentAndLieOnTheCone) {
  const GraspContacts g = irregularGrasp();
  const double mu = 0.4;
  const Eigen::Matrix<double, 6, Eigen::Dynamic> w = edgeWrenches(g, cone(mu, 7));
  ASSERT_EQ(w.cols(), 35);
  for (int c = 0; c < 5; ++c) {
    const Eigen::Vector3d n = g.contacts[c].normal.normalized();
    const Eigen::Vector3d p = g.contacts[c].position_m;
    for (int k = 0; k < 7; ++k) {
      const Eigen::Vector3d f = w.col(7 * c + k).head<3>();
      EXPECT_NEAR(f.dot(n), 1.0, 1e-12);
      EXPECT_NEAR((f - n).norm(), mu, 1e-12);
      const Eigen::Vector3d torque = (p - g.center_m).cross(f) / g.torque_radius_m;
      EXPECT_LT((w.col(7 * c + k).tail<3>() - torque).norm(), 1e-12);
    }
  }
}

TEST(GraspQuality, OnlyTheNormalsDirectionCounts) {
  const GraspQuality unit = graspQuality(equatorGrasp(3, 0.04), cone(0.5));
  for (double scale : {1e-300, 1e-3, 7.0, 1e300}) {
    GraspContacts g = equatorGrasp(3, 0.04);
    for (PointContact& c : g.contacts) c.normal *= scale;
    EXPECT_NEAR(graspQuality(g, cone(0.5)).epsilon_l1, unit.epsilon_l1, 1e-9) << scale;
  }
}

TEST(GraspQuality, AGivenTangentIsTheFirstEdgesDirection) {
  PointContact c{Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0, 0, -2), Eigen::Vector3d(1, 1, 0.5)};
  EXPECT_LT((firstConeEdgeTangent(c) - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 1e-12);
  c.tangent.reset();
  const Eigen::Vector3d t = firstConeEdgeTangent(c);
  EXPECT_NEAR(t.norm(), 1.0, 1e-12);
  EXPECT_NEAR(t.z(), 0.0, 1e-12);
}

// ---- misuse --------------------------------------------------------------------------------

TEST(GraspQuality, MisuseIsRejectedWithAMessage) {
  const GraspContacts g = equatorGrasp(3, 0.04);
  auto message = [](auto f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message([&] { graspQuality(g, cone(-0.1)); }).find("friction"), std::string::npos);
  EXPECT_NE(message([&] { graspQuality(g, cone(std::nan(""))); }).find("friction"), std::string::npos);
  EXPECT_NE(message([&] { graspQuality(g, cone(0.5, 2)); }).find("edges"), std::string::npos);
  GraspContacts none = g;
  none.contacts.clear();
  EXPECT_NE(message([&] { graspQuality(none, cone(0.5)); }).find("contact"), std::string::npos);
  GraspContacts zero = g;
  zero.contacts[1].normal = Eigen::Vector3d::Zero();
  EXPECT_NE(message([&] { graspQuality(zero, cone(0.5)); }).find("contacts[1].normal"), std::string::npos);
  GraspContacts radius = g;
  radius.torque_radius_m = 0;
  EXPECT_NE(message([&] { graspQuality(radius, cone(0.5)); }).find("torque_radius_m"), std::string::npos);
  GraspContacts along = g;
  along.contacts[0].tangent = along.contacts[0].normal;
  EXPECT_NE(message([&] { graspQuality(along, cone(0.5)); }).find("tangent"), std::string::npos);
}

// ---- the contacts file ---------------------------------------------------------------------

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/grasp_quality_" + name + ".json";
  std::ofstream(path) << text;
  return path;
}

TEST(GraspContactsFile, ReadsContactsRadiusAndCentre) {
  const std::string path = writeTemp("good", R"({"torque_radius_m": 0.04, "center_m": [0, 0, 1],
      "contacts": [{"position_m": [0.04, 0, 1], "normal": [-2, 0, 0]},
                   {"position_m": [-0.04, 0, 1], "normal": [1, 0, 0]}]})");
  const GraspContacts g = readGraspContacts(path);
  EXPECT_EQ(g.torque_radius_m, 0.04);
  ASSERT_EQ(g.contacts.size(), 2u);
  EXPECT_EQ(g.center_m, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(g.contacts[0].position_m, Eigen::Vector3d(0.04, 0, 1));
  EXPECT_EQ(g.contacts[0].normal, Eigen::Vector3d(-2, 0, 0));
}

TEST(GraspContactsFile, EachBadFileGetsOneClearError) {
  const struct {
    std::string name, text, names;
  } cases[] = {
      {"not_json", "{\"torque_radius_m\": 0.04, ", "not_json"},
      {"unknown_key", R"({"torque_radius_m": 0.04, "contacts": [], "friction": 1})", "friction"},
      {"unknown_contact_key", R"({"torque_radius_m": 0.04, "contacts": [{"position_m": [0,0,0], "normal": [1,0,0], "force": 2}]})", "force"},
      {"no_contacts", R"({"torque_radius_m": 0.04, "contacts": []})", "at least one contact"},
      {"no_radius", R"({"contacts": [{"position_m": [0,0,0], "normal": [1,0,0]}]})", "torque_radius_m"},
      {"negative_radius", R"({"torque_radius_m": -1, "contacts": [{"position_m": [0,0,0], "normal": [1,0,0]}]})", "torque_radius_m"},
      {"zero_normal", R"({"torque_radius_m": 0.04, "contacts": [{"position_m": [0,0,0], "normal": [1,0,0]}, {"position_m": [0,0,0], "normal": [0,0,0]}]})", "contacts[1].normal"},
      {"short_normal", R"({"torque_radius_m": 0.04, "contacts": [{"position_m": [0,0,0], "normal": [1,0]}]})", "contacts[0].normal"},
      {"no_position", R"({"torque_radius_m": 0.04, "contacts": [{"normal": [1,0,0]}]})", "contacts[0].position_m"},
      {"nan_position", R"({"torque_radius_m": 0.04, "contacts": [{"position_m": [0,"NaN",0], "normal": [1,0,0]}]})", "contacts[0].position_m"},
      {"infinite_normal", R"({"torque_radius_m": 0.04, "contacts": [{"position_m": [0,0,0], "normal": ["Infinity",0,0]}]})", "contacts[0].normal"},
      {"bad_center", R"({"torque_radius_m": 0.04, "center_m": [0, 0], "contacts": [{"position_m": [0,0,0], "normal": [1,0,0]}]})", "center_m"},
  };
  for (const auto& c : cases) {
    const std::string path = writeTemp(c.name, c.text);
    try {
      readGraspContacts(path);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << c.name << ": " << what;
      EXPECT_NE(what.find(c.names), std::string::npos) << c.name << ": " << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << c.name << ": " << what;
    }
  }
  EXPECT_THROW(readGraspContacts("/nonexistent/contacts.json"), Error);
}

}  // namespace
}  // namespace apprentice::grasp
