#include "host/grasp/grasp_quality.h"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "common/error.h"
#include "common/files.h"
#include "host/grasp/convex_hull.h"

namespace apprentice::grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The origin counts as strictly inside the wrench space when it is deeper than this fraction of
// the largest edge wrench: on a facet, to rounding, is not force closure.
constexpr double kInsideTolerance = 1e-9;

std::string contactField(size_t i, const char* key) {
  return "contacts[" + std::to_string(i) + "]." + key;
}

void requireFinite(const Eigen::Vector3d& v, const std::string& field, const std::string& where) {
  if (!v.allFinite()) throw Error(where + ": " + field + " has a non-finite entry");
}

void validate(const GraspContacts& grasp, const FrictionCone& cone, const std::string& where) {
  if (!std::isfinite(cone.friction_coefficient) || cone.friction_coefficient < 0) {
    std::ostringstream s;
    s << where << ": the friction coefficient mu must be a finite number >= 0, got "
      << cone.friction_coefficient;
    throw Error(s.str());
  }
  if (cone.edges < 3)
    throw Error(where + ": a friction cone needs at least 3 edges, got " + std::to_string(cone.edges));
  if (!std::isfinite(grasp.torque_radius_m) || grasp.torque_radius_m <= 0) {
    std::ostringstream s;
    s << where << ": torque_radius_m must be a finite radius > 0 (m), got " << grasp.torque_radius_m;
    throw Error(s.str());
  }
  requireFinite(grasp.center_m, "center_m", where);
  if (grasp.contacts.empty()) throw Error(where + ": a grasp needs at least one contact, got none");
  for (size_t i = 0; i < grasp.contacts.size(); ++i) {
    const PointContact& c = grasp.contacts[i];
    requireFinite(c.position_m, contactField(i, "position_m"), where);
    requireFinite(c.normal, contactField(i, "normal"), where);
    if (c.normal.stableNorm() == 0) throw Error(where + ": " + contactField(i, "normal") + " is zero");
    if (c.tangent) {
      requireFinite(*c.tangent, contactField(i, "tangent"), where);
      const Eigen::Vector3d n = c.normal.stableNormalized();
      const Eigen::Vector3d t = *c.tangent - c.tangent->dot(n) * n;
      if (!(t.norm() > 1e-9 * c.tangent->norm()))
        throw Error(where + ": " + contactField(i, "tangent") + " is zero or along the normal");
    }
  }
}

// A file's [x, y, z] array, checked for length and finite entries.
Eigen::Vector3d vector3(const google::protobuf::RepeatedField<double>& v, const std::string& field,
                        const std::string& where) {
  if (v.size() != 3)
    throw Error(where + ": " + field + " must be [x, y, z], got " + std::to_string(v.size()) +
                " numbers");
  const Eigen::Vector3d out(v[0], v[1], v[2]);
  requireFinite(out, field, where);
  return out;
}

// The JSON parser's message in the file's terms, on one line: its first line (the rest shows
// the input around the fault), unknown keys named as such.
std::string jsonFault(const std::string& parser_message) {
  std::string m = parser_message.substr(0, parser_message.find('\n'));
  const std::string unknown = ": Cannot find field.";
  if (m.size() > unknown.size() && m.compare(m.size() - unknown.size(), unknown.size(), unknown) == 0) {
    std::string key = m.substr(0, m.size() - unknown.size());  // "key" or "(contacts[1]) key"
    if (!key.empty() && key[0] == '(') {
      const size_t close = key.find(") ");
      if (close != std::string::npos)
        return "unknown key \"" + key.substr(close + 2) + "\" in " + key.substr(1, close - 1) +
               " (a contact has position_m and normal)";
    }
    return "unknown key \"" + key + "\" (the file has torque_radius_m, contacts and center_m)";
  }
  if (m.find("Root element must be a message") != std::string::npos) return "not a JSON object";
  return m;
}

}  // namespace

Eigen::Vector3d firstConeEdgeTangent(const PointContact& contact) {
  const Eigen::Vector3d n = contact.normal.stableNormalized();
  if (contact.tangent) return (*contact.tangent - contact.tangent->dot(n) * n).stableNormalized();
  Eigen::Index axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  return n.cross(Eigen::Vector3d::Unit(axis)).normalized();
}

Eigen::Matrix<double, 6, Eigen::Dynamic> edgeWrenches(const GraspContacts& grasp, const FrictionCone& cone) {
  validate(grasp, cone, "grasp quality");
  const int e = cone.edges;
  const double mu = cone.friction_coefficient;
  Eigen::Matrix<double, 6, Eigen::Dynamic> w(6, static_cast<Eigen::Index>(grasp.contacts.size()) * e);
  for (size_t i = 0; i < grasp.contacts.size(); ++i) {
    const PointContact& c = grasp.contacts[i];
    const Eigen::Vector3d n = c.normal.stableNormalized();
    const Eigen::Vector3d t1 = firstConeEdgeTangent(c);
    const Eigen::Vector3d t2 = n.cross(t1);
    const Eigen::Vector3d arm = c.position_m - grasp.center_m;
    for (int k = 0; k < e; ++k) {
      const double a = 2 * kPi * k / e;
      const Eigen::Vector3d f = n + mu * (std::cos(a) * t1 + std::sin(a) * t2);
      const Eigen::Index col = static_cast<Eigen::Index>(i) * e + k;
      w.col(col).head<3>() = f;
      w.col(col).tail<3>() = arm.cross(f) / grasp.torque_radius_m;
    }
  }
  return w;
}

GraspQuality graspQuality(const GraspContacts& grasp, const FrictionCone& cone) {
  const Eigen::Matrix<double, 6, Eigen::Dynamic> w = edgeWrenches(grasp, cone);
  const ConvexHull hull = convexHull(w);
  GraspQuality q;
  q.wrench_space_dimension = hull.affine_rank;
  if (!hull.fullDimensional()) return q;  // flat: no volume, the origin on no interior
  q.volume_l1 = hull.volume;
  const double depth = hull.depth(Eigen::VectorXd::Zero(6));
  const double scale = w.colwise().norm().maxCoeff();
  if (depth > kInsideTolerance * scale) {
    q.force_closure = true;
    q.epsilon_l1 = depth;
  }
  return q;
}

GraspContacts graspContactsFromFile(const GraspContactsFile& file, const std::string& where) {
  GraspContacts g;
  g.torque_radius_m = file.torque_radius_m();
  if (!std::isfinite(g.torque_radius_m) || g.torque_radius_m <= 0) {
    std::ostringstream s;
    s << where << ": torque_radius_m must be a finite radius > 0 (m), got ";
    if (g.torque_radius_m == 0) s << "0 or none";  // proto3: an absent key reads as 0
    else s << g.torque_radius_m;
    throw Error(s.str());
  }
  if (file.center_m_size() > 0) g.center_m = vector3(file.center_m(), "center_m", where);
  if (file.contacts_size() == 0) throw Error(where + ": a grasp needs at least one contact, got none");
  for (int i = 0; i < file.contacts_size(); ++i) {
    const GraspContactEntry& e = file.contacts(i);
    const size_t index = static_cast<size_t>(i);
    PointContact c;
    c.position_m = vector3(e.position_m(), contactField(index, "position_m"), where);
    c.normal = vector3(e.normal(), contactField(index, "normal"), where);
    g.contacts.push_back(c);
  }
  validate(g, FrictionCone{}, where);
  return g;
}

GraspContacts readGraspContacts(const std::string& path) {
  const std::string text = readFile(path);
  GraspContactsFile file;
  try {
    parseJson(text, file, path);
  } catch (const Error& e) {
    std::string what = e.what();
    const std::string prefix = path + ": ";  // parseJson's
    if (what.compare(0, prefix.size(), prefix) == 0) what.erase(0, prefix.size());
    throw Error(prefix + jsonFault(what));
  }
  return graspContactsFromFile(file, path);
}

}  // namespace apprentice::grasp
