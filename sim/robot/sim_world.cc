#include "sim/robot/sim_world.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <Simbody.h>

#include "common/error.h"
#include "sim/robot/contact_geometry.h"

namespace apprentice::sim {
namespace {

constexpr double kDefaultObjectFriction = 0.8;
constexpr double kTableFriction = 0.6;
constexpr double kGravity_m_s2 = 9.81;
/// Load-time overlap tolerance (m): resting contact is fine, interpenetration is not.
constexpr double kOverlapTolerance_m = 1e-3;
/// Joint end stops (N m / rad) and jaw end stops (N / m); dissipation (s / m or s / rad).
constexpr double kJointStopStiffness[ur5::kJoints] = {2e4, 2e4, 2e4, 4e3, 4e3, 4e3};
constexpr double kJawStopStiffness_n_m = 2e5;
constexpr double kStopDissipation = 1.0;

std::string objName(const SceneObject& o, int i) {
  return o.name().empty() ? "objects[" + std::to_string(i) + "]" : "object '" + o.name() + "'";
}

bool finite3(const sim::Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

Solid solidOf(const SceneObject& o) {
  Solid s;
  if (o.shape() == SceneObject::SHAPE_BOX) {
    s.kind = Solid::Kind::kBox;
    s.half_m = SimTK::Vec3(o.size_m().x() / 2, o.size_m().y() / 2, o.size_m().z() / 2);
  } else {
    s.kind = Solid::Kind::kCylinder;
    s.half_m = SimTK::Vec3(o.size_m().x() / 2, o.size_m().x() / 2, o.size_m().z() / 2);
  }
  return s;
}

Solid tableSolid(const Table& t) {
  Solid s;
  s.kind = Solid::Kind::kBox;
  s.half_m = SimTK::Vec3(t.size_m().x() / 2, t.size_m().y() / 2, t.size_m().z() / 2);
  return s;
}

/// The table's slab frame: centred in the slab, so its top face is at the scene's center_m.
SimTK::Transform tableFrame(const Table& t) {
  return SimTK::Transform(SimTK::Vec3(t.center_m().x(), t.center_m().y(),
                                      t.center_m().z() - t.size_m().z() / 2));
}

SimTK::Transform poseOf(const Pose3& p) {
  const SimTK::Quaternion q(SimTK::Vec4(p.qw(), p.qx(), p.qy(), p.qz()));
  return SimTK::Transform(SimTK::Rotation(q),
                          SimTK::Vec3(p.position_m().x(), p.position_m().y(), p.position_m().z()));
}

RigidPose toRigidPose(const SimTK::Transform& X) {
  RigidPose out{};
  for (int i = 0; i < 3; ++i) out.position_m[i] = X.p()[i];
  SimTK::Quaternion q = X.R().convertRotationToQuaternion();
  if (q[0] < 0) q = SimTK::Quaternion(-q.asVec4());  // canonical: w >= 0
  for (int i = 0; i < 4; ++i) out.quaternion[i] = q[i];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.rotation[r][c] = X.R()[r][c];
  return out;
}

/// Deepest penetration of solid a (pose Xa) into solid b (pose Xb), sampled on a's surface.
double overlapDepth(const Solid& a, const SimTK::Transform& Xa, const Solid& b,
                    const SimTK::Transform& Xb) {
  const SimTK::Vec3 d = Xa.p() - Xb.p();
  if (d.norm() > a.boundingRadius_m() + b.boundingRadius_m()) return 0.0;
  double deepest = 0.0;
  std::vector<SimTK::Vec3> pts = surfaceSamples(a, 9);
  pts.push_back(SimTK::Vec3(0));  // a wholly inside b
  for (const SimTK::Vec3& p_a : pts) {
    const SimTK::Vec3 p_b = ~Xb * (Xa * p_a);
    const Penetration pen = penetrate(b, p_b);
    if (pen.inside) deepest = std::max(deepest, pen.depth_m);
  }
  return deepest;
}

}  // namespace

Scene defaultScene() {
  Scene s;
  s.set_name("empty");
  Table* t = s.mutable_table();
  t->mutable_size_m()->set_x(1.6);
  t->mutable_size_m()->set_y(1.2);
  t->mutable_size_m()->set_z(0.75);
  t->mutable_center_m()->set_x(-0.2);
  return s;
}

Scene validateScene(const Scene& in) {
  Scene s = in;
  const Table& t = s.table();
  const bool table_unset = t.size_m().x() == 0 && t.size_m().y() == 0 && t.size_m().z() == 0 &&
                           t.center_m().x() == 0 && t.center_m().y() == 0 &&
                           t.center_m().z() == 0;
  if (table_unset) {
    *s.mutable_table() = defaultScene().table();
  } else {
    if (!finite3(t.size_m()) || t.size_m().x() <= 0 || t.size_m().y() <= 0 ||
        t.size_m().z() <= 0)
      throw Error("scene: table.size_m must be positive and finite (got " +
                  std::to_string(t.size_m().x()) + ", " + std::to_string(t.size_m().y()) +
                  ", " + std::to_string(t.size_m().z()) + ")");
    if (!finite3(t.center_m())) throw Error("scene: table.center_m is not finite");
  }
  if (s.initial_joints_rad_size() != 0 && s.initial_joints_rad_size() != ur5::kJoints)
    throw Error("scene: initial_joints_rad needs 6 values or none (got " +
                std::to_string(s.initial_joints_rad_size()) + ")");
  if (s.initial_joints_rad_size() == 0)
    for (double q : ur5::kHome_rad) s.add_initial_joints_rad(q);
  for (int j = 0; j < ur5::kJoints; ++j) {
    const double q = s.initial_joints_rad(j);
    if (!std::isfinite(q) || std::abs(q) > ur5::kPositionMax_rad[j])
      throw Error("scene: initial_joints_rad[" + std::to_string(j) + "] = " +
                  std::to_string(q) + " is outside the joint limit +-" +
                  std::to_string(ur5::kPositionMax_rad[j]));
  }
  std::set<std::string> names;
  for (int i = 0; i < s.objects_size(); ++i) {
    SceneObject& o = *s.mutable_objects(i);
    const std::string who = "scene: " + objName(o, i);
    if (o.name().empty()) throw Error(who + ": name is empty");
    if (!names.insert(o.name()).second) throw Error(who + ": name is not unique");
    if (o.shape() != SceneObject::SHAPE_BOX && o.shape() != SceneObject::SHAPE_CYLINDER)
      throw Error(who + ": unknown shape " + std::to_string(o.shape()));
    const sim::Vec3& sz = o.size_m();
    if (!finite3(sz)) throw Error(who + ": size_m is not finite");
    if (o.shape() == SceneObject::SHAPE_BOX) {
      if (sz.x() <= 0 || sz.y() <= 0 || sz.z() <= 0)
        throw Error(who + ": box size_m must be positive in x, y and z");
    } else {
      if (sz.x() <= 0 || sz.z() <= 0)
        throw Error(who + ": cylinder size_m.x (diameter) and .z (height) must be positive");
      if (sz.y() != 0 && std::abs(sz.y() - sz.x()) > 1e-9)
        throw Error(who + ": cylinder size_m.y must be 0 or equal to x (the diameter)");
    }
    if (!std::isfinite(o.mass_kg()) || o.mass_kg() <= 0)
      throw Error(who + ": mass_kg must be positive (got " + std::to_string(o.mass_kg()) + ")");
    if (!std::isfinite(o.friction()) || o.friction() < 0)
      throw Error(who + ": friction must be >= 0 (got " + std::to_string(o.friction()) + ")");
    if (o.friction() == 0) o.set_friction(kDefaultObjectFriction);
    Pose3& p = *o.mutable_pose();
    if (!finite3(p.position_m())) throw Error(who + ": pose.position_m is not finite");
    const double qn = std::sqrt(p.qw() * p.qw() + p.qx() * p.qx() + p.qy() * p.qy() +
                                p.qz() * p.qz());
    if (!std::isfinite(qn) || std::abs(qn - 1.0) > 1e-3)
      throw Error(who + ": pose quaternion (qw, qx, qy, qz) is not a unit quaternion (norm " +
                  std::to_string(qn) + ")");
    p.set_qw(p.qw() / qn);
    p.set_qx(p.qx() / qn);
    p.set_qy(p.qy() / qn);
    p.set_qz(p.qz() / qn);
  }
  // No object may start inside the table or inside another object.
  const Solid table = tableSolid(s.table());
  const SimTK::Transform X_table = tableFrame(s.table());
  for (int i = 0; i < s.objects_size(); ++i) {
    const SceneObject& a = s.objects(i);
    const Solid sa = solidOf(a);
    const SimTK::Transform Xa = poseOf(a.pose());
    const double d_table = overlapDepth(sa, Xa, table, X_table);
    if (d_table > kOverlapTolerance_m)
      throw Error("scene: " + objName(a, i) + " starts " + std::to_string(d_table * 1000) +
                  " mm inside the table (its top is at z = " +
                  std::to_string(s.table().center_m().z()) + " m)");
    for (int j = 0; j < i; ++j) {
      const SceneObject& b = s.objects(j);
      const Solid sb = solidOf(b);
      const SimTK::Transform Xb = poseOf(b.pose());
      const double d = std::max(overlapDepth(sa, Xa, sb, Xb), overlapDepth(sb, Xb, sa, Xa));
      if (d > kOverlapTolerance_m)
        throw Error("scene: " + objName(a, i) + " and " + objName(b, j) + " interpenetrate by " +
                    std::to_string(d * 1000) + " mm");
    }
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// The contact model (compliant, with friction) and the actuators, as one Simbody force element.
//
// Contacts are found by probing: points fixed on one body's surface (object corners and rims,
// pad faces, finger tips) are tested against the solids of the others. A probe at depth delta
// with penetration rate delta_dot gets the normal force f_n = max(0, k delta + c delta_dot)
// (spring-damper) and a tangential force from a Cundall-Strack spring-slider: an anchor point
// on the other body, fixed when contact starts, pulls the probe back with -k_t d_t - c_t v_t,
// limited by the Coulomb cone |f_t| <= mu f_n; when the cone is exceeded the anchor slides.
// Unlike velocity-regularized friction this holds a grasped object without creep. Anchors are
// updated once per control period, between integrator calls, so the force is a smooth function
// of the state inside every integration interval.
// ---------------------------------------------------------------------------------------------
namespace {

struct ProbeSet {
  SimTK::MobilizedBodyIndex body;
  std::vector<SimTK::Vec3> points_B;
  double mass_kg;
  double friction;
  int n_ref;      // probes expected in contact at once: the stiffness is shared among them
  int jaw = -1;   // 0 or 1 for pad probes (squeeze force is measured on these)
  double radius_m = 0.0;  // bounding radius of the points about the body origin
};

struct Target {
  SimTK::MobilizedBodyIndex body;  // Ground for the table and the floor
  SimTK::Transform X_BS;           // solid frame in the body frame
  Solid solid;
  double mass_kg;  // infinity for the ground
  double friction;
};

struct Pair {
  int probes;
  int target;
  double k_n, c_n;  // per probe
};

struct Anchor {
  bool active = false;
  SimTK::Vec3 station_T{0.0};  // anchor point, in the target body's frame
};

class WorldForces : public SimTK::Force::Custom::Implementation {
 public:
  WorldForces(const SimTK::SimbodyMatterSubsystem& matter) : matter_(matter) {}

  std::vector<ProbeSet> probe_sets;
  std::vector<Target> targets;
  std::vector<Pair> pairs;
  std::vector<std::vector<Anchor>> anchors;  // [pair][probe]
  SimTK::MobilizedBodyIndex joints[ur5::kJoints];
  SimTK::MobilizedBodyIndex jaws[2];
  double torque_nm[ur5::kJoints] = {0, 0, 0, 0, 0, 0};
  double grip_force_n = 0.0;

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    for (int j = 0; j < ur5::kJoints; ++j)
      matter_.getMobilizedBody(joints[j]).applyOneMobilityForce(s, SimTK::MobilizerUIndex(0),
                                                                torque_nm[j], mobility_forces);
    // One actuator drives both jaws (each slider's +x opens), so the squeeze is the force.
    for (SimTK::MobilizedBodyIndex jaw : jaws)
      matter_.getMobilizedBody(jaw).applyOneMobilityForce(s, SimTK::MobilizerUIndex(0),
                                                          grip_force_n, mobility_forces);
    contacts(s, &body_forces, nullptr);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  /// One probe-set/target pair in Ground at the cached kinematics: the probes' body frame,
  /// the target's body and solid frames, whether their bounding spheres touch, and the
  /// pair's Coulomb coefficient.
  struct PairFrames {
    const Pair& pair;
    const ProbeSet& probes;
    const Target& target;
    const SimTK::Transform& X_GA;
    const SimTK::Transform& X_GT;
    SimTK::Transform X_GS;
    bool near;
    double mu;
  };
  PairFrames pairFrames(size_t pi) const {
    const Pair& pr = pairs[pi];
    const ProbeSet& ps = probe_sets[pr.probes];
    const Target& tg = targets[pr.target];
    const SimTK::Transform& X_GA = X_[ps.body];
    const SimTK::Transform& X_GT = X_[tg.body];
    const SimTK::Transform X_GS = X_GT * tg.X_BS;
    const bool near = (X_GA.p() - X_GS.p()).norm() <= ps.radius_m + tg.solid.boundingRadius_m();
    return {pr, ps, tg, X_GA, X_GT, X_GS, near, std::sqrt(ps.friction * tg.friction)};
  }

  /// Evaluates every contact; adds forces to body_forces and/or sums pad normal forces.
  void contacts(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>* body_forces,
                double pad_normal_n[2]) const {
    using namespace SimTK;
    cacheKinematics(s);
    for (size_t pi = 0; pi < pairs.size(); ++pi) {
      const PairFrames f = pairFrames(pi);
      if (!f.near) continue;
      const Pair& pr = f.pair;
      const ProbeSet& ps = f.probes;
      const Target& tg = f.target;
      const Transform &X_GA = f.X_GA, &X_GT = f.X_GT, &X_GS = f.X_GS;
      const double mu = f.mu;
      for (size_t k = 0; k < ps.points_B.size(); ++k) {
        const SimTK::Vec3 p_G = X_GA * ps.points_B[k];
        const Penetration pen = penetrate(tg.solid, ~X_GS * p_G);
        if (!pen.inside) continue;
        const SimTK::Vec3 n_G = X_GS.R() * SimTK::Vec3(pen.normal);
        const SimTK::Vec3 v_rel = pointVelocity(ps.body, p_G) - pointVelocity(tg.body, p_G);
        const double v_n = dot(v_rel, n_G);
        const double f_n = std::max(0.0, pr.k_n * pen.depth_m - pr.c_n * v_n);
        const SimTK::Vec3 v_t = v_rel - v_n * n_G;
        SimTK::Vec3 f_t = -pr.c_n * v_t;
        const Anchor& an = anchors[pi][k];
        if (an.active) {
          SimTK::Vec3 d = p_G - X_GT * an.station_T;
          d -= dot(d, n_G) * n_G;
          f_t -= pr.k_n * d;
        }
        const double ft_norm = f_t.norm();
        if (ft_norm > mu * f_n && ft_norm > 0) f_t *= mu * f_n / ft_norm;
        const SimTK::Vec3 F = f_n * n_G + f_t;
        if (body_forces) {
          // Spatial force about each body's origin: (moment, force), in Ground.
          (*body_forces)[ps.body] += SpatialVec((p_G - X_GA.p()) % F, F);
          (*body_forces)[tg.body] -= SpatialVec((p_G - X_GT.p()) % F, F);
        }
        if (pad_normal_n && ps.jaw >= 0) pad_normal_n[ps.jaw] += f_n;
      }
    }
  }

  /// Spring-slider bookkeeping at the end of a control period (state realized to Velocity).
  void updateAnchors(const SimTK::State& s) {
    using namespace SimTK;
    cacheKinematics(s);
    for (size_t pi = 0; pi < pairs.size(); ++pi) {
      const PairFrames f = pairFrames(pi);
      const Pair& pr = f.pair;
      const ProbeSet& ps = f.probes;
      const Target& tg = f.target;
      const Transform &X_GA = f.X_GA, &X_GT = f.X_GT, &X_GS = f.X_GS;
      const bool near = f.near;
      const double mu = f.mu;
      for (size_t k = 0; k < ps.points_B.size(); ++k) {
        Anchor& an = anchors[pi][k];
        if (!near) {
          an.active = false;
          continue;
        }
        const SimTK::Vec3 p_G = X_GA * ps.points_B[k];
        const Penetration pen = penetrate(tg.solid, ~X_GS * p_G);
        if (!pen.inside) {
          an.active = false;
          continue;
        }
        if (!an.active) {
          an.active = true;
          an.station_T = ~X_GT * p_G;
          continue;
        }
        const SimTK::Vec3 n_G = X_GS.R() * SimTK::Vec3(pen.normal);
        const SimTK::Vec3 v_rel = pointVelocity(ps.body, p_G) - pointVelocity(tg.body, p_G);
        const double f_n = std::max(0.0, pr.k_n * pen.depth_m - pr.c_n * dot(v_rel, n_G));
        SimTK::Vec3 d = p_G - X_GT * an.station_T;
        d -= dot(d, n_G) * n_G;
        const double spring = pr.k_n * d.norm();
        if (spring > mu * f_n) {
          // Slide: the anchor follows so that the spring sits on the friction cone.
          const SimTK::Vec3 d_cone = spring > 0 ? d * (mu * f_n / spring) : SimTK::Vec3(0);
          an.station_T = ~X_GT * (p_G - d_cone);
        }
      }
    }
  }

 private:
  // Body poses and spatial velocities, read from the state once per evaluation (each State
  // cache access costs a lookup and a dynamic_cast).
  void cacheKinematics(const SimTK::State& s) const {
    const int nb = matter_.getNumBodies();
    X_.resize(nb);
    V_.resize(nb);
    for (SimTK::MobilizedBodyIndex b(0); b < nb; ++b) {
      const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(b);
      X_[b] = mb.getBodyTransform(s);
      V_[b] = mb.getBodyVelocity(s);
    }
  }
  // Velocity in Ground of the point of body b that is at p_G now.
  SimTK::Vec3 pointVelocity(SimTK::MobilizedBodyIndex b, const SimTK::Vec3& p_G) const {
    return V_[b][1] + V_[b][0] % (p_G - X_[b].p());
  }
  const SimTK::SimbodyMatterSubsystem& matter_;
  mutable std::vector<SimTK::Transform> X_;
  mutable std::vector<SimTK::SpatialVec> V_;
};

}  // namespace

struct SimWorld::Model {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  SimTK::MobilizedBody joints[ur5::kJoints];
  SimTK::MobilizedBody flange;
  SimTK::MobilizedBody jaws[2];
  std::vector<SimTK::MobilizedBody> objects;
  WorldForces* world_forces = nullptr;  // owned by the force subsystem
  std::unique_ptr<SimTK::Integrator> integrator;
  SimTK::State scratch;  // for kinematics and gravity at arbitrary q
  Scene scene;
  uint64_t time_us = 0;
  uint64_t steps = 0;
  double torque_nm[ur5::kJoints] = {0, 0, 0, 0, 0, 0};
  double grip_force_n = 0.0;

  Model() : matter(system), forces(system) {}

  const SimTK::State& state() const { return integrator->getState(); }
};

namespace {

SimTK::MassProperties linkMassProperties(int i) {
  using namespace SimTK;
  const SimTK::Vec3 com(ur5::kLinkCom_m[i][0], ur5::kLinkCom_m[i][1], ur5::kLinkCom_m[i][2]);
  const Inertia I_com(ur5::linkInertia(i, 0), ur5::linkInertia(i, 1), ur5::linkInertia(i, 2));
  return MassProperties(ur5::kLinkMass_kg[i], com,
                        I_com.shiftFromMassCenter(-com, ur5::kLinkMass_kg[i]));
}

SimTK::MassProperties brickMassProperties(double m, const SimTK::Vec3& com,
                                          const SimTK::Vec3& half) {
  using namespace SimTK;
  const Inertia I_com = Inertia(UnitInertia::brick(half[0], half[1], half[2])) * m;
  return MassProperties(m, com, I_com.shiftFromMassCenter(-com, m));
}

/// The smallest mass an object shows at any surface point for any force direction:
/// 1 / m_eff = 1 / m + r^2 / I_min (r: bounding radius). Contacts on a tall, light box act on
/// much less than its mass (they also turn it), and the contact stiffness must respect that.
double contactMass(const SceneObject& o) {
  const Solid s = solidOf(o);
  const double m = o.mass_kg();
  double i_min;
  if (s.kind == Solid::Kind::kBox) {
    const double a = 2 * s.half_m[0], b = 2 * s.half_m[1], c = 2 * s.half_m[2];
    i_min = m / 12 * std::min({b * b + c * c, a * a + c * c, a * a + b * b});
  } else {
    const double r = s.half_m[0], h = 2 * s.half_m[2];
    i_min = std::min(m * r * r / 2, m * (3 * r * r + h * h) / 12);
  }
  const double r = s.boundingRadius_m();
  return 1.0 / (1.0 / m + r * r / i_min);
}

}  // namespace

SimWorld::SimWorld(const SimWorldOptions& options) : options_(options) {
  if (options_.control_period_us == 0 || options_.integrator_step_us == 0 ||
      options_.control_period_us % options_.integrator_step_us != 0)
    throw Error("SimWorldOptions: integrator_step_us (" +
                std::to_string(options_.integrator_step_us) +
                ") must be positive and divide control_period_us (" +
                std::to_string(options_.control_period_us) + ")");
  if (!(options_.contact_frequency_hz > 0) || !(options_.contact_damping_ratio >= 0))
    throw Error("SimWorldOptions: contact_frequency_hz must be > 0, damping ratio >= 0");
  loadScene(defaultScene());
}

SimWorld::~SimWorld() = default;

void SimWorld::loadScene(const Scene& scene_in) {
  using namespace SimTK;
  const Scene scene = validateScene(scene_in);
  auto m = std::make_unique<Model>();
  m->scene = scene;
  m->matter.setShowDefaultGeometry(false);
  Force::Gravity(m->forces, m->matter, -ZAxis, kGravity_m_s2);

  // The arm: link frame i = frame i-1 * Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i) (standard DH). A
  // Pin turns about the common z of F and M, so F = frame i-1 and X_MB = Tz(d) Tx(a) Rx(alpha).
  MobilizedBody parent = m->matter.Ground();
  for (int i = 0; i < ur5::kJoints; ++i) {
    const Transform X_MB(Rotation(ur5::kDhAlpha_rad[i], XAxis),
                         SimTK::Vec3(ur5::kDhA_m[i], 0, ur5::kDhD_m[i]));
    Body::Rigid link(linkMassProperties(i));
    MobilizedBody::Pin pin(parent, Transform(), link, ~X_MB);
    m->joints[i] = pin;
    Force::MobilityLinearDamper(m->forces, pin, MobilizerUIndex(0),
                                ur5::kJointDamping_nms_rad[i]);
    Force::MobilityLinearStop(m->forces, pin, MobilizerQIndex(0), kJointStopStiffness[i],
                              kStopDissipation, -ur5::kPositionMax_rad[i],
                              ur5::kPositionMax_rad[i]);
    parent = pin;
  }
  m->flange = parent;

  // The gripper: palm welded to the flange, two jaws sliding along the flange y axis, coupled
  // so that they move symmetrically (q = half the opening, for each jaw).
  Body::Rigid palm(brickMassProperties(
      ur5::kGripperMass_kg,
      SimTK::Vec3(ur5::kGripperCom_m[0], ur5::kGripperCom_m[1], ur5::kGripperCom_m[2]),
      SimTK::Vec3(ur5::kGripperBoxSize_m[0] / 2, ur5::kGripperBoxSize_m[1] / 2,
           ur5::kGripperBoxSize_m[2] / 2)));
  MobilizedBody::Weld palm_mb(m->flange, Transform(), palm, Transform());
  // Jaw frame: x = opening direction, y and z across the pad; pad inner face at x = 0.
  const SimTK::Vec3 pad_half(ur5::kPadThickness_m / 2, ur5::kPadWidth_m / 2, ur5::kPadLength_m / 2);
  for (int j = 0; j < 2; ++j) {
    Body::Rigid jaw(brickMassProperties(ur5::kJawMass_kg, SimTK::Vec3(pad_half[0], 0, 0), pad_half));
    const Rotation R_PF(j == 0 ? Pi / 2 : -Pi / 2, ZAxis);  // x_F = +y or -y of the flange
    MobilizedBody::Slider slider(palm_mb, Transform(R_PF, SimTK::Vec3(0, 0, ur5::kPadCenterZ_m)), jaw,
                                 Transform());
    m->jaws[j] = slider;
    Force::MobilityLinearDamper(m->forces, slider, MobilizerUIndex(0), ur5::kJawDamping_ns_m);
  }
  Force::MobilityLinearStop(m->forces, m->jaws[0], MobilizerQIndex(0), kJawStopStiffness_n_m,
                            kStopDissipation, ur5::kWidthMin_m / 2, ur5::kWidthMax_m / 2);
  Constraint::CoordinateCoupler(
      m->matter, new Function::Linear(Vector(SimTK::Vec3(1, -1, 0))),
      std::vector<MobilizedBodyIndex>{m->jaws[0].getMobilizedBodyIndex(),
                                      m->jaws[1].getMobilizedBodyIndex()},
      std::vector<MobilizerQIndex>{MobilizerQIndex(0), MobilizerQIndex(0)});

  // Objects: free rigid bodies of uniform density.
  for (int i = 0; i < scene.objects_size(); ++i) {
    const SceneObject& o = scene.objects(i);
    const Solid s = solidOf(o);
    const Inertia I =
        Inertia(s.kind == Solid::Kind::kBox
                    ? UnitInertia::brick(s.half_m[0], s.half_m[1], s.half_m[2])
                    : UnitInertia::cylinderAlongZ(s.half_m[0], s.half_m[2])) *
        o.mass_kg();
    Body::Rigid body(MassProperties(o.mass_kg(), SimTK::Vec3(0), I));
    m->objects.push_back(MobilizedBody::Free(m->matter.Ground(), Transform(), body, Transform()));
  }

  // Contacts.
  auto* wf = new WorldForces(m->matter);
  const double omega = 2 * Pi * options_.contact_frequency_hz;
  const double zeta = options_.contact_damping_ratio;
  const double inf = std::numeric_limits<double>::infinity();
  // Targets: 0 = table slab, 1 = floor (a slab under the table's legs), 2.. = objects.
  {
    Target table{m->matter.Ground().getMobilizedBodyIndex(), tableFrame(scene.table()),
                 tableSolid(scene.table()), inf, kTableFriction};
    wf->targets.push_back(table);
    Target floor = table;
    floor.solid.half_m = SimTK::Vec3(20, 20, 0.5);
    floor.X_BS = Transform(SimTK::Vec3(scene.table().center_m().x(), scene.table().center_m().y(),
                                scene.table().center_m().z() - scene.table().size_m().z() - 0.5));
    wf->targets.push_back(floor);
  }
  const int first_object_target = static_cast<int>(wf->targets.size());
  for (int i = 0; i < scene.objects_size(); ++i)
    wf->targets.push_back(Target{m->objects[i].getMobilizedBodyIndex(), Transform(),
                                 solidOf(scene.objects(i)), contactMass(scene.objects(i)),
                                 scene.objects(i).friction()});
  auto addProbes = [&](ProbeSet ps) {
    for (const SimTK::Vec3& p : ps.points_B) ps.radius_m = std::max(ps.radius_m, p.norm());
    wf->probe_sets.push_back(std::move(ps));
    return static_cast<int>(wf->probe_sets.size()) - 1;
  };
  auto addPair = [&](int probes, int target) {
    const ProbeSet& ps = wf->probe_sets[probes];
    const double m_eff = std::min(ps.mass_kg, wf->targets[target].mass_kg);
    Pair pr{probes, target, m_eff * omega * omega / ps.n_ref, 2 * zeta * omega * m_eff / ps.n_ref};
    wf->pairs.push_back(pr);
    wf->anchors.emplace_back(ps.points_B.size());
  };
  std::vector<int> object_probes;
  for (int i = 0; i < scene.objects_size(); ++i) {
    const SceneObject& o = scene.objects(i);
    const Solid s = solidOf(o);
    object_probes.push_back(addProbes(ProbeSet{m->objects[i].getMobilizedBodyIndex(),
                                               surfaceProbes(s, 12), contactMass(o), o.friction(),
                                               s.kind == Solid::Kind::kBox ? 8 : 13}));
  }
  // The palm's underside (between and around the fingers' roots), against the table and the
  // objects: an object pushed up between the jaws stops at the palm.
  int palm_probes;
  {
    ProbeSet palm_ps{palm_mb.getMobilizedBodyIndex(), {}, ur5::kGripperMass_kg, kTableFriction, 9,
                     -1};
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b)
        palm_ps.points_B.emplace_back(a * ur5::kGripperBoxSize_m[0] / 2,
                                      b * ur5::kGripperBoxSize_m[1] / 2,
                                      ur5::kGripperBoxSize_m[2]);
    palm_probes = addProbes(palm_ps);
  }
  addPair(palm_probes, 0);
  for (int i = 0; i < scene.objects_size(); ++i) addPair(palm_probes, first_object_target + i);
  std::vector<int> pad_probes, tip_probes;
  for (int j = 0; j < 2; ++j) {
    ProbeSet pad{m->jaws[j].getMobilizedBodyIndex(), {}, ur5::kJawMass_kg, ur5::kPadFriction,
                 15, j};
    for (int a = -1; a <= 1; ++a)
      for (int b = -2; b <= 2; ++b)
        pad.points_B.emplace_back(0.0, a * 0.8 * pad_half[1], b * 0.45 * pad_half[2]);
    pad_probes.push_back(addProbes(pad));
    ProbeSet tip{m->jaws[j].getMobilizedBodyIndex(), {}, ur5::kJawMass_kg, ur5::kPadFriction,
                 4, -1};
    // The finger's end face, behind the pad surface so that a grasped object loads the pad.
    for (int a = -1; a <= 1; a += 2)
      for (double x : {0.5 * pad_half[0], 2 * pad_half[0]})
        tip.points_B.emplace_back(x, a * pad_half[1], pad_half[2]);
    tip_probes.push_back(addProbes(tip));
  }
  for (int i = 0; i < scene.objects_size(); ++i) {
    addPair(object_probes[i], 0);
    addPair(object_probes[i], 1);
    for (int j = 0; j < scene.objects_size(); ++j)
      if (j != i) addPair(object_probes[i], first_object_target + j);
  }
  for (int j = 0; j < 2; ++j) {
    addPair(tip_probes[j], 0);
    for (int i = 0; i < scene.objects_size(); ++i) {
      addPair(pad_probes[j], first_object_target + i);
      addPair(tip_probes[j], first_object_target + i);
    }
  }
  for (int i = 0; i < ur5::kJoints; ++i) wf->joints[i] = m->joints[i].getMobilizedBodyIndex();
  for (int j = 0; j < 2; ++j) wf->jaws[j] = m->jaws[j].getMobilizedBodyIndex();
  m->world_forces = wf;
  Force::Custom(m->forces, wf);

  // Initial state: joints, gripper open, objects at their poses.
  m->system.realizeTopology();
  State s = m->system.getDefaultState();
  for (int i = 0; i < ur5::kJoints; ++i) m->joints[i].setOneQ(s, 0, scene.initial_joints_rad(i));
  for (auto& jaw : m->jaws) jaw.setOneQ(s, 0, ur5::kWidthMax_m / 2);
  for (int i = 0; i < scene.objects_size(); ++i)
    m->objects[i].setQToFitTransform(s, poseOf(scene.objects(i).pose()));
  m->system.realize(s, Stage::Velocity);
  m->scratch = s;

  auto integ = std::make_unique<SemiExplicitEulerIntegrator>(
      m->system, options_.integrator_step_us * 1e-6);
  integ->setAllowInterpolation(false);
  integ->setConstraintTolerance(1e-7);
  integ->initialize(s);
  m->integrator = std::move(integ);
  model_ = std::move(m);
}

const Scene& SimWorld::scene() const { return model_->scene; }

void SimWorld::reset() { loadScene(Scene(model_->scene)); }

void SimWorld::setJointTorques(const double torque_nm[ur5::kJoints]) {
  for (int i = 0; i < ur5::kJoints; ++i) {
    const double t = std::isfinite(torque_nm[i]) ? torque_nm[i] : 0.0;
    model_->torque_nm[i] = std::clamp(t, -ur5::kTorqueMax_nm[i], ur5::kTorqueMax_nm[i]);
  }
}

void SimWorld::setGripperForce(double force_n) {
  const double f = std::isfinite(force_n) ? force_n : 0.0;
  model_->grip_force_n = std::clamp(f, -ur5::kGripForceMax_n, ur5::kGripForceMax_n);
}

void SimWorld::step() {
  using namespace SimTK;
  Model& m = *model_;
  // Commands and friction anchors change between integration intervals only: tell the
  // integrator that everything from Dynamics on must be recomputed.
  State& s = m.integrator->updAdvancedState();
  m.system.realize(s, Stage::Velocity);
  m.world_forces->updateAnchors(s);
  std::copy(m.torque_nm, m.torque_nm + ur5::kJoints, m.world_forces->torque_nm);
  m.world_forces->grip_force_n = m.grip_force_n;
  s.invalidateAllCacheAtOrAbove(Stage::Dynamics);
  m.integrator->reinitialize(Stage::Dynamics, false);
  const uint64_t next_us = m.time_us + options_.control_period_us;
  const double t_next = static_cast<double>(next_us) * 1e-6;
  const int before = m.integrator->getNumStepsTaken();
  try {
    while (m.integrator->getTime() < t_next - 1e-9) m.integrator->stepTo(t_next);
  } catch (const std::exception& e) {
    throw Error("sim: Simbody failed to advance scene '" + m.scene.name() + "' at t = " +
                std::to_string(m.time_us * 1e-6) + " s: " + e.what());
  }
  const Vector& q = m.integrator->getState().getQ();
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]))
      throw Error("sim: the state of scene '" + m.scene.name() + "' diverged at t = " +
                  std::to_string(next_us * 1e-6) + " s");
  m.steps += static_cast<uint64_t>(std::max(0, m.integrator->getNumStepsTaken() - before));
  m.time_us = next_us;
}

uint64_t SimWorld::time_us() const { return model_->time_us; }
uint32_t SimWorld::controlPeriod_us() const { return options_.control_period_us; }
uint64_t SimWorld::integratorSteps() const { return model_->steps; }

void SimWorld::jointPositions(double out_rad[ur5::kJoints]) const {
  for (int i = 0; i < ur5::kJoints; ++i) out_rad[i] = model_->joints[i].getOneQ(model_->state(), 0);
}

void SimWorld::jointVelocities(double out_rad_s[ur5::kJoints]) const {
  for (int i = 0; i < ur5::kJoints; ++i)
    out_rad_s[i] = model_->joints[i].getOneU(model_->state(), 0);
}

double SimWorld::gripperWidth_m() const { return 2.0 * model_->jaws[0].getOneQ(model_->state(), 0); }

double SimWorld::gripperVelocity_m_s() const {
  return 2.0 * model_->jaws[0].getOneU(model_->state(), 0);
}

double SimWorld::gripperSqueezeForce_n() const {
  double pad_n[2] = {0, 0};
  model_->world_forces->contacts(model_->state(), nullptr, pad_n);
  return (pad_n[0] + pad_n[1]) / 2.0;
}

std::vector<ObjectPose> SimWorld::objectPoses() const {
  std::vector<ObjectPose> out;
  for (int i = 0; i < model_->scene.objects_size(); ++i) {
    const RigidPose p = toRigidPose(model_->objects[i].getBodyTransform(model_->state()));
    ObjectPose op;
    op.set_name(model_->scene.objects(i).name());
    Pose3* pose = op.mutable_pose();
    pose->mutable_position_m()->set_x(p.position_m[0]);
    pose->mutable_position_m()->set_y(p.position_m[1]);
    pose->mutable_position_m()->set_z(p.position_m[2]);
    pose->set_qw(p.quaternion[0]);
    pose->set_qx(p.quaternion[1]);
    pose->set_qy(p.quaternion[2]);
    pose->set_qz(p.quaternion[3]);
    out.push_back(op);
  }
  return out;
}

RigidPose SimWorld::objectPose(const std::string& name) const {
  for (int i = 0; i < model_->scene.objects_size(); ++i)
    if (model_->scene.objects(i).name() == name)
      return toRigidPose(model_->objects[i].getBodyTransform(model_->state()));
  throw Error("sim: no object named '" + name + "' in scene '" + model_->scene.name() + "'");
}

void SimWorld::setObjectPose(const std::string& name, const RigidPose& pose, const double linear_m_s[3],
                             const double angular_rad_s[3]) {
  Model& m = *model_;
  int index = -1;
  for (int i = 0; i < m.scene.objects_size(); ++i)
    if (m.scene.objects(i).name() == name) index = i;
  if (index < 0) throw Error("sim: no object named '" + name + "' in scene '" + m.scene.name() + "'");
  double norm2 = 0;
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(pose.quaternion[k]))
      throw Error("sim: object '" + name + "': the pose's quaternion is not finite");
    norm2 += pose.quaternion[k] * pose.quaternion[k];
  }
  if (std::abs(std::sqrt(norm2) - 1.0) > 1e-3)
    throw Error("sim: object '" + name + "': the pose's quaternion is not of unit norm");
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(pose.position_m[k]) || !std::isfinite(linear_m_s[k]) || !std::isfinite(angular_rad_s[k]))
      throw Error("sim: object '" + name + "': a position or velocity is not finite");
  const SimTK::Quaternion q(SimTK::Vec4(pose.quaternion[0], pose.quaternion[1], pose.quaternion[2], pose.quaternion[3]));
  const SimTK::Transform X(SimTK::Rotation(q), SimTK::Vec3(pose.position_m[0], pose.position_m[1], pose.position_m[2]));
  // A Free mobilizer's u is the angular velocity, then the origin's linear velocity, both in
  // Ground (the base frame).
  SimTK::State& s = m.integrator->updAdvancedState();
  m.objects[static_cast<size_t>(index)].setQToFitTransform(s, X);
  m.objects[static_cast<size_t>(index)].setUToFitVelocity(
      s, SimTK::SpatialVec(SimTK::Vec3(angular_rad_s[0], angular_rad_s[1], angular_rad_s[2]),
                    SimTK::Vec3(linear_m_s[0], linear_m_s[1], linear_m_s[2])));
  m.system.realize(s, SimTK::Stage::Velocity);
  m.integrator->reinitialize(SimTK::Stage::Position, false);
}

RigidPose SimWorld::toolPose() const {
  const SimTK::Transform X = model_->flange.getBodyTransform(model_->state()) *
                             SimTK::Transform(SimTK::Vec3(0, 0, ur5::kTcpOffsetZ_m));
  return toRigidPose(X);
}

RigidPose SimWorld::flangePose() const {
  return toRigidPose(model_->flange.getBodyTransform(model_->state()));
}

std::vector<VisualPart> SimWorld::robotParts() const {
  using namespace SimTK;
  using V3 = SimTK::Vec3;
  const State& s = model_->state();
  std::vector<VisualPart> parts;
  // A cylinder of diameter d from a to b.
  auto cylinder = [&parts](const V3& a, const V3& b, double d) {
    const V3 axis = b - a;
    const double len = axis.norm();
    if (len < 1e-6) return;
    VisualPart p{VisualPart::Shape::kCylinder, {d, d, len}, {}};
    p.pose = toRigidPose(Transform(Rotation(UnitVec3(axis), ZAxis), (a + b) / 2));
    parts.push_back(p);
  };
  auto box = [&parts](const Transform& X, const V3& size) {
    VisualPart p{VisualPart::Shape::kBox, {size[0], size[1], size[2]}, toRigidPose(X)};
    parts.push_back(p);
  };
  cylinder(V3(0, 0, -0.02), V3(0, 0, ur5::kDhD_m[0] - 0.03), 0.13);  // pedestal
  Transform prev;  // frame i-1 in the base frame; the base itself first
  for (int i = 0; i < ur5::kJoints; ++i) {
    const Transform X = model_->joints[i].getBodyTransform(s);
    const double d = i < 3 ? 2 * ur5::kLinkRadius_m * 0.75 : 2 * ur5::kLinkRadius_m * 0.6;
    // Frame i = frame i-1 * Rz(q) Tz(d) Tx(a) Rx(alpha): along z_{i-1} by d, then x_i by a.
    const V3 mid = prev.p() + prev.R().getAxisUnitVec(ZAxis) * ur5::kDhD_m[i];
    cylinder(prev.p(), mid, d);
    cylinder(mid, X.p(), d);
    prev = X;
  }
  const Transform flange = model_->flange.getBodyTransform(s);
  box(flange * Transform(V3(ur5::kGripperCom_m[0], ur5::kGripperCom_m[1], ur5::kGripperCom_m[2])),
      V3(ur5::kGripperBoxSize_m[0], ur5::kGripperBoxSize_m[1], ur5::kGripperBoxSize_m[2]));
  // Jaw frame: x = opening direction, z along the flange's, pad inner face at x = 0, pad
  // centre at z = 0. The finger reaches up to the palm's face.
  const double palm_face_z = ur5::kGripperCom_m[2] + ur5::kGripperBoxSize_m[2] / 2;
  const double finger_top = palm_face_z - ur5::kPadCenterZ_m, finger_bottom = ur5::kPadLength_m / 2;
  for (int j = 0; j < 2; ++j)
    box(model_->jaws[j].getBodyTransform(s) *
            Transform(V3(ur5::kPadThickness_m / 2, 0, (finger_top + finger_bottom) / 2)),
        V3(ur5::kPadThickness_m, ur5::kPadWidth_m, finger_bottom - finger_top));
  return parts;
}

RigidPose SimWorld::toolPoseAt(const double q_rad[ur5::kJoints]) const {
  SimTK::State& s = model_->scratch;
  for (int i = 0; i < ur5::kJoints; ++i) model_->joints[i].setOneQ(s, 0, q_rad[i]);
  model_->system.realize(s, SimTK::Stage::Position);
  return toRigidPose(model_->flange.getBodyTransform(s) *
                     SimTK::Transform(SimTK::Vec3(0, 0, ur5::kTcpOffsetZ_m)));
}

void SimWorld::gravityTorques(const double q_rad[ur5::kJoints],
                              double out_nm[ur5::kJoints]) const {
  using namespace SimTK;
  const Model& m = *model_;
  State& s = model_->scratch;
  for (int i = 0; i < ur5::kJoints; ++i) m.joints[i].setOneQ(s, 0, q_rad[i]);
  s.updU() = 0;
  m.system.realize(s, Stage::Velocity);
  // Gravity on the arm and the gripper only (objects are not the robot's payload model).
  Vector_<SpatialVec> F(m.matter.getNumBodies(), SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  for (MobilizedBodyIndex b(1); b < m.matter.getNumBodies(); ++b) {
    const MobilizedBody& mb = m.matter.getMobilizedBody(b);
    bool is_object = false;
    for (const MobilizedBody& o : m.objects)
      if (o.getMobilizedBodyIndex() == b) is_object = true;
    if (is_object) continue;
    mb.applyForceToBodyPoint(s, mb.getBodyMassCenterStation(s),
                             SimTK::Vec3(0, 0, -kGravity_m_s2 * mb.getBodyMass(s)), F);
  }
  // residual = M udot + C - f_applied with udot = 0, u = 0: the forces that hold still.
  Vector residual;
  m.matter.calcResidualForceIgnoringConstraints(s, Vector(s.getNU(), 0.0), F,
                                                Vector(s.getNU(), 0.0), residual);
  for (int i = 0; i < ur5::kJoints; ++i)
    out_nm[i] = m.joints[i].getOneFromUPartition(s, 0, residual);
}

}  // namespace apprentice::sim
