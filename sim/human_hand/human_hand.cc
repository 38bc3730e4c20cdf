#include "sim/human_hand/human_hand.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace apprentice::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Where the hand meets the object, which decides the final wrist pose and approach.
enum class Approach {
  kSideWrap,       // palm against a standing object, fingers around it, thumb up
  kTopWrap,        // palm down onto an object lying on the table, fingers around it
  kSidePrecision,  // object between thumb and fingertips, from the side
  kTopPower,       // palm down on top of the object (power sphere)
  kTopPrecision,   // fingertips around the object's top (precision disc)
  kUnder,          // palm up under a flat object (platform)
};

// A grasp type: its objects' size range and the final posture at the smallest and the largest
// object (degrees: thumb radial, palmar, mcp, ip; index abd, mcp, pip; little abd, mcp, pip).
struct GraspSpec {
  const char* name;
  const char* objects[2];
  double size_min_m, size_max_m;
  double small[10];
  double large[10];
  Approach approach;
  bool preshape_opens;  // false for platform: the hand is flat from the start
  double wrist_deg[3];  // yaw, pitch, roll people add for this grasp (e.g. the thumb along a
                        // glass's axis for abducted_thumb)
};

// Cutkosky (1989) numbers 1-4, 5, 6, 7, 11, 12, 16 (fig. 4.15).
const GraspSpec kGrasps[] = {
    {"large_diameter", {"binder", "box"}, 0.06, 0.10,
     {50, 50, 35, 30, 2, 50, 55, 2, 55, 60}, {55, 50, 20, 15, 2, 35, 35, 2, 40, 40},
     Approach::kSideWrap, true, {0, 0, 0}},
    {"small_diameter", {"broom handle", "bar"}, 0.02, 0.035,
     {40, 40, 50, 45, 0, 70, 95, 0, 75, 95}, {45, 45, 40, 35, 0, 62, 85, 0, 68, 88},
     Approach::kTopWrap, true, {20, 0, 0}},
    {"medium_wrap", {"bottle", "can"}, 0.035, 0.06,
     {35, 30, 40, 35, 2, 58, 75, 2, 62, 78}, {40, 35, 30, 25, 2, 48, 60, 2, 52, 62},
     Approach::kSideWrap, true, {0, 0, -15}},
    {"abducted_thumb", {"glass", "jar"}, 0.04, 0.06,
     {75, 15, 5, 5, 2, 55, 70, 2, 60, 72}, {78, 15, 5, 5, 2, 48, 60, 2, 52, 62},
     Approach::kSideWrap, true, {0, -25, 0}},
    {"light_tool", {"screwdriver", "pen"}, 0.015, 0.03,
     {25, 25, 30, 30, 0, 35, 40, 0, 70, 95}, {28, 25, 25, 25, 0, 30, 35, 0, 65, 90},
     Approach::kTopWrap, true, {-25, 15, 0}},
    {"four_finger_thumb", {"cassette", "book edge"}, 0.03, 0.08,
     {55, 55, 25, 20, 8, 40, 25, 8, 45, 30}, {60, 55, 10, 5, 8, 25, 10, 8, 30, 15},
     Approach::kSidePrecision, true, {0, 0, 20}},
    {"three_finger_thumb", {"marker", "small box"}, 0.02, 0.06,
     {50, 55, 30, 25, 5, 45, 30, 0, 75, 95}, {55, 55, 15, 10, 5, 30, 15, 0, 75, 95},
     Approach::kTopPrecision, true, {15, 0, 0}},
    {"power_sphere", {"ball", "orange"}, 0.06, 0.09,
     {52, 62, 25, 18, 22, 45, 40, 25, 50, 45}, {55, 62, 18, 12, 25, 35, 30, 28, 40, 35},
     Approach::kTopPower, true, {0, 0, 0}},
    {"precision_disc", {"lid", "cd"}, 0.06, 0.10,
     {55, 60, 20, 15, 18, 30, 20, 22, 35, 22}, {60, 60, 10, 5, 22, 20, 10, 25, 25, 12},
     Approach::kTopPrecision, true, {-15, 10, 0}},
    {"platform", {"plate", "tray"}, 0.15, 0.30,
     {15, 5, 5, 5, 2, 5, 5, 2, 5, 5}, {15, 5, 5, 5, 2, 5, 5, 2, 5, 5},
     Approach::kUnder, false, {0, 0, 0}},
};
constexpr int kGraspCount = sizeof(kGrasps) / sizeof(kGrasps[0]);
constexpr int kFourFingerThumb = 5;

Eigen::Matrix<double, 10, 1> toVector(const HandPosture& p) {
  Eigen::Matrix<double, 10, 1> v;
  v << p.thumb.radial_rad, p.thumb.palmar_rad, p.thumb.mcp_flexion_rad, p.thumb.ip_flexion_rad,
      p.index.abduction_rad, p.index.mcp_flexion_rad, p.index.pip_flexion_rad,
      p.little.abduction_rad, p.little.mcp_flexion_rad, p.little.pip_flexion_rad;
  return v;
}

HandPosture fromVector(const Eigen::Matrix<double, 10, 1>& v) {
  HandPosture p;
  p.thumb = {v(0), v(1), v(2), v(3)};
  p.index = {v(4), v(5), v(6)};
  p.little = {v(7), v(8), v(9)};
  return p;
}

// Planar finger chain: direction of a segment flexed by phi towards the palm (-z).
Eigen::Vector3d flexed(double phi) { return {std::cos(phi), 0.0, -std::sin(phi)}; }

Eigen::Vector3d longFingerTip(const Eigen::Vector3d& base, const Eigen::Vector3d& seg,
                              const FingerPosture& f, double spread_sign, double nail_m) {
  const double phi1 = f.mcp_flexion_rad, phi2 = phi1 + f.pip_flexion_rad,
               phi3 = phi2 + f.pip_flexion_rad * 2.0 / 3.0;
  Eigen::Vector3d tip = seg(0) * flexed(phi1) + seg(1) * flexed(phi2) + seg(2) * flexed(phi3);
  tip += nail_m * Eigen::Vector3d(std::sin(phi3), 0.0, std::cos(phi3));  // dorsal of the nail
  return base + Eigen::AngleAxisd(spread_sign * f.abduction_rad, Eigen::Vector3d::UnitZ()) * tip;
}

Eigen::Vector3d thumbTip(const Eigen::Vector3d& base, const Eigen::Vector3d& seg,
                         const ThumbPosture& t, double nail_m) {
  // Metacarpal direction: radial angle in the palm plane, then palmar out of it.
  const Eigen::Vector3d u(std::cos(t.palmar_rad) * std::cos(t.radial_rad),
                          std::cos(t.palmar_rad) * std::sin(t.radial_rad),
                          -std::sin(t.palmar_rad));
  // The thumb curls towards the palm side of the fingers.
  Eigen::Vector3d w(0.35, -0.55, -0.75);
  Eigen::Vector3d c = w - w.dot(u) * u;
  c.normalize();
  const double phi2 = t.mcp_flexion_rad, phi3 = phi2 + t.ip_flexion_rad;
  Eigen::Vector3d tip = seg(0) * u + seg(1) * (std::cos(phi2) * u + std::sin(phi2) * c) +
                        seg(2) * (std::cos(phi3) * u + std::sin(phi3) * c);
  tip += -nail_m * (std::cos(phi3) * c - std::sin(phi3) * u);  // nail faces away from the curl
  return base + tip;
}

double minimumJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

// Hand-frame axes (columns x distal, y radial, z dorsal) in the transmitter frame at grasp.
Eigen::Matrix3d baseOrientation(Approach a) {
  Eigen::Matrix3d r;
  switch (a) {
    case Approach::kSideWrap:
    case Approach::kSidePrecision:
      r.col(0) = Eigen::Vector3d::UnitX();
      r.col(1) = Eigen::Vector3d::UnitZ();
      r.col(2) = -Eigen::Vector3d::UnitY();
      break;
    case Approach::kTopWrap:
    case Approach::kTopPower:
    case Approach::kTopPrecision:
      r.col(0) = Eigen::Vector3d::UnitX();
      r.col(1) = Eigen::Vector3d::UnitY();
      r.col(2) = Eigen::Vector3d::UnitZ();
      break;
    case Approach::kUnder:
      r.col(0) = Eigen::Vector3d::UnitX();
      r.col(1) = -Eigen::Vector3d::UnitY();
      r.col(2) = -Eigen::Vector3d::UnitZ();
      break;
  }
  return r;
}

// The object's centre in the hand frame at grasp (m), for hand scale s and object size d.
Eigen::Vector3d objectInHand(Approach a, double s, double d) {
  switch (a) {
    case Approach::kSideWrap:
    case Approach::kTopWrap: return {0.035 * s, 0.0, -(0.028 + d / 2)};
    case Approach::kSidePrecision: return {0.095 * s, 0.01 * s, -0.045 * s};
    case Approach::kTopPower: return {0.045 * s, 0.0, -(0.03 + 0.9 * d / 2)};
    case Approach::kTopPrecision: return {0.085 * s, 0.0, -0.065 * s};
    case Approach::kUnder: return {0.04 * s, 0.0, -0.04};
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Matrix3d yawPitchRoll(const Eigen::Vector3d& ypr) {
  return (Eigen::AngleAxisd(ypr(0), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ypr(1), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ypr(2), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A styled user's way of holding a type (GraspStyle), applied to the type's final posture v.
void applyStyle(const GraspStyle& st, Eigen::Matrix<double, 10, 1>& v) {
  v(0) += st.thumb_radial_rad;
  v(1) += st.thumb_palmar_rad;
  v(2) *= st.thumb_flexion_scale;
  v(3) *= st.thumb_flexion_scale;
  Eigen::Vector3d little = v.segment<3>(7), target = little;
  switch (st.little) {
    case LittleFinger::kAsTheType: return;
    case LittleFinger::kTucked: target << 0.0, 80 * kDeg, 95 * kDeg; break;
    case LittleFinger::kTrailing: target << little(0) + 12 * kDeg, 0.4 * little(1), 0.4 * little(2); break;
    case LittleFinger::kJoining: target = v.segment<3>(4); break;  // the index's abduction and flexion
  }
  v.segment<3>(7) = (1 - st.little_amount) * little + st.little_amount * target;
}

// Progress of the motion against time for a hesitation: the phase rate dips (a raised cosine)
// to a tenth for `pause` of the grasp's time, centred where the phase is at `at`.
double hesitationPhase(double tau, double at, double pause) {
  const double r = 1.0 / (1.0 - 0.45 * pause);  // the rate outside the dip, so phase(1) = 1
  const double start = at / r - 0.275 * pause;
  const double x = std::clamp((tau - start) / pause, 0.0, 1.0);
  const double dip = pause * (x / 2 - std::sin(2 * M_PI * x) / (4 * M_PI));
  return std::clamp(r * (tau - 0.9 * dip), 0.0, 1.0);
}

// The approach direction d turned by angle towards `towards` (unit vectors), in their plane.
Eigen::Vector3d turnedTowards(const Eigen::Vector3d& d, const Eigen::Vector3d& towards, double angle) {
  Eigen::Vector3d e = towards - towards.dot(d) * d;
  if (e.norm() < 1e-6) return d;
  e.normalize();
  return (std::cos(angle) * d + std::sin(angle) * e).normalized();
}

int graspIndex(const std::string& name) {
  for (int i = 0; i < kGraspCount; ++i)
    if (name == kGrasps[i].name) return i;
  throw std::invalid_argument("unknown grasp type '" + name + "'");
}

}  // namespace

HandPosture interpolate(const HandPosture& a, const HandPosture& b, double s) {
  return fromVector((1 - s) * toVector(a) + s * toVector(b));
}

HandPosture fromDegrees(const double d[10]) {
  HandPosture p;
  p.thumb = {d[0] * kDeg, d[1] * kDeg, d[2] * kDeg, d[3] * kDeg};
  p.index = {d[4] * kDeg, d[5] * kDeg, d[6] * kDeg};
  p.little = {d[7] * kDeg, d[8] * kDeg, d[9] * kDeg};
  return p;
}

HandPosture preshapeOf(const HandPosture& final_posture, double opening) {
  HandPosture p = final_posture;
  p.thumb.mcp_flexion_rad *= opening;
  p.thumb.ip_flexion_rad *= opening;
  p.index.mcp_flexion_rad *= opening;
  p.index.pip_flexion_rad *= opening;
  p.little.mcp_flexion_rad *= opening;
  p.little.pip_flexion_rad *= opening;
  return p;
}

HandGeometry HandGeometry::scaled(double s) const {
  HandGeometry g = *this;
  g.index_base_m *= s;
  g.little_base_m *= s;
  g.thumb_base_m *= s;
  g.index_segments_m *= s;
  g.little_segments_m *= s;
  g.thumb_segments_m *= s;
  return g;
}

FingertipPositions fingertips(const HandGeometry& g, const HandPosture& p) {
  FingertipPositions f;
  f.thumb_m = thumbTip(g.thumb_base_m, g.thumb_segments_m, p.thumb, g.nail_sensor_offset_m);
  f.index_m = longFingerTip(g.index_base_m, g.index_segments_m, p.index, +1.0,
                            g.nail_sensor_offset_m);
  f.little_m = longFingerTip(g.little_base_m, g.little_segments_m, p.little, -1.0,
                             g.nail_sensor_offset_m);
  return f;
}

const std::vector<std::string>& emulatedGraspNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& g : kGrasps) n.push_back(g.name);
    return n;
  }();
  return names;
}

GraspPlacement graspPlacement(int gi, double hand_scale, double size_m) {
  if (gi < 0 || gi >= kGraspCount) throw std::invalid_argument("grasp index out of range");
  const GraspSpec& spec = kGrasps[gi];
  GraspPlacement p;
  const Eigen::Vector3d grasp_wrist(spec.wrist_deg[0] * kDeg, spec.wrist_deg[1] * kDeg, spec.wrist_deg[2] * kDeg);
  p.hand_axes = baseOrientation(spec.approach) * yawPitchRoll(grasp_wrist);
  p.object_in_hand_m = objectInHand(spec.approach, hand_scale, size_m);
  p.preshape_opens = spec.preshape_opens;
  return p;
}

HumanUser HumanUser::fromSeed(uint64_t seed) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 0x5DEECE66Dull);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  HumanUser h;
  h.seed = seed;
  h.hand_scale = 0.85 + 0.30 * u(rng);
  h.finger_spread_rad = 4.0 * kDeg * n(rng);
  h.four_finger_spread_rad = (-6.0 + 18.0 * u(rng)) * kDeg;  // some spread wide, some don't
  h.mean_duration_s = 0.7 + 0.65 * u(rng);
  h.preshape_opening = 0.35 + 0.15 * u(rng);
  h.prepare_end = 0.3 + 0.15 * u(rng);
  h.approach_end = 0.78 + 0.1 * u(rng);
  h.wrist_offset_rad = Eigen::Vector3d(n(rng), n(rng), n(rng)) * 10.0 * kDeg;
  h.start_offset_m = Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.05;
  HandGeometry g = HandGeometry{}.scaled(h.hand_scale);
  // Finger proportions differ by a few percent between people.
  g.index_segments_m *= 1.0 + 0.05 * n(rng);
  g.little_segments_m *= 1.0 + 0.05 * n(rng);
  g.thumb_segments_m *= 1.0 + 0.05 * n(rng);
  h.geometry = g;
  for (int i = 0; i < kGraspCount; ++i) {
    Eigen::Matrix<double, 10, 1> s;
    for (int j = 0; j < 10; ++j) {
      const bool abduction = j == 4 || j == 7;
      s(j) = (abduction ? 3.0 : 7.0) * kDeg * n(rng);
    }
    h.style_rad.push_back(s);
  }
  return h;
}

std::string HumanUser::name() const { return "user" + std::to_string(seed); }

HumanGraspEmulator::HumanGraspEmulator(HumanUser user, GloveNoise noise)
    : user_(std::move(user)), noise_(noise) {
  if (user_.style_rad.size() != static_cast<size_t>(kGraspCount))
    throw std::invalid_argument("human user has no style for every grasp type");
  if (!user_.grasp_styles.empty() && user_.grasp_styles.size() != static_cast<size_t>(kGraspCount))
    throw std::invalid_argument("styled human user has no way of performing every grasp type");
  for (double s : user_.sensor_noise_scale)
    if (!(s >= 0) || !std::isfinite(s)) throw std::invalid_argument("sensor noise scale must be >= 0");
  if (!(user_.timing.time_jitter_s >= 0) || !(user_.timing.drop_probability >= 0) ||
      !(user_.timing.drop_probability < 1))
    throw std::invalid_argument("sample timing: jitter must be >= 0 and drop probability in [0, 1)");
}

HandPosture HumanGraspEmulator::finalPosture(int gi, double size_m) const {
  if (gi < 0 || gi >= kGraspCount) throw std::invalid_argument("grasp index out of range");
  const GraspSpec& spec = kGrasps[gi];
  const double s = std::clamp((size_m - spec.size_min_m) / (spec.size_max_m - spec.size_min_m),
                              0.0, 1.0);
  Eigen::Matrix<double, 10, 1> v =
      (1 - s) * toVector(fromDegrees(spec.small)) + s * toVector(fromDegrees(spec.large));
  v += user_.style_rad[static_cast<size_t>(gi)];
  v(4) += user_.finger_spread_rad;
  v(7) += user_.finger_spread_rad;
  if (gi == kFourFingerThumb) {
    v(4) += user_.four_finger_spread_rad;
    v(7) += user_.four_finger_spread_rad;
  }
  if (!user_.grasp_styles.empty()) applyStyle(user_.grasp_styles[static_cast<size_t>(gi)], v);
  return fromVector(v);
}

GraspTrial HumanGraspEmulator::perform(const std::string& grasp, uint64_t trial_seed) const {
  const int gi = graspIndex(grasp);
  const GraspSpec& spec = kGrasps[gi];
  std::mt19937_64 rng(trial_seed ^ (user_.seed * 0xD1B54A32D192ED03ull));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);

  // A styled user's trials draw their extra randomness from a stream of their own, so the
  // unstyled emulator's draws (and recordings) stay as they are.
  const GraspStyle* style = user_.grasp_styles.empty() ? nullptr : &user_.grasp_styles[static_cast<size_t>(gi)];
  std::mt19937_64 style_rng(trial_seed * 0xBF58476D1CE4E5B9ull ^ (user_.seed + 0x2545F4914F6CDD1Dull));

  GraspTrial trial;
  trial.grasp = spec.name;
  const int object = static_cast<int>(rng() % 2);
  trial.object = spec.objects[object];
  trial.object_size_m = spec.size_min_m + (spec.size_max_m - spec.size_min_m) * u(rng);
  trial.duration_s = std::clamp(user_.mean_duration_s * (0.9 + 0.2 * u(rng)), 0.6, 1.5);
  double pause = 0;  // a hesitation's share of the grasp's time
  if (style && style->speed == SpeedProfile::kHesitation) {
    pause = style->hesitation_s / (trial.duration_s + style->hesitation_s);
    trial.duration_s += style->hesitation_s;
  }

  // Postures: relaxed at rest, the preshape formed during prepare, the final one at closure.
  HandPosture final_posture = finalPosture(gi, trial.object_size_m);
  {
    Eigen::Matrix<double, 10, 1> v = toVector(final_posture);
    for (int j = 0; j < 10; ++j) v(j) += 3.0 * kDeg * n(rng);
    final_posture = fromVector(v);
  }
  HandPosture preshape = final_posture;
  if (spec.preshape_opens) {
    const double k = std::clamp(user_.preshape_opening + 0.05 * n(rng), 0.1, 0.8);
    preshape = preshapeOf(final_posture, k);
  }
  const double relaxed_deg[10] = {30, 20, 20, 15, 3, 25, 30, 3, 30, 35};
  HandPosture relaxed = fromDegrees(relaxed_deg);
  {
    Eigen::Matrix<double, 10, 1> v = toVector(relaxed);
    for (int j = 0; j < 10; ++j) v(j) += 4.0 * kDeg * n(rng);
    relaxed = fromVector(v);
  }

  // Wrist: where the object is, the final hand pose on it, and a pre-grasp point the hand
  // passes on its way in (along the approach direction).
  const Eigen::Vector3d object_pos(0.40 + 0.10 * (2 * u(rng) - 1), 0.15 * (2 * u(rng) - 1),
                                   spec.approach == Approach::kUnder ? 0.10 : trial.object_size_m / 2);
  const Eigen::Vector3d trial_wrist = Eigen::Vector3d(n(rng), n(rng), n(rng)) * 5.0 * kDeg;
  Eigen::Vector3d grasp_wrist(spec.wrist_deg[0] * kDeg, spec.wrist_deg[1] * kDeg,
                              spec.wrist_deg[2] * kDeg);
  if (style) grasp_wrist += Eigen::Vector3d(0, style->wrist_pitch_rad, style->wrist_roll_rad);
  const Eigen::Matrix3d r_final = yawPitchRoll(user_.wrist_offset_rad + trial_wrist) *
                                  baseOrientation(spec.approach) * yawPitchRoll(grasp_wrist);
  const Eigen::Vector3d p_final =
      object_pos - r_final * objectInHand(spec.approach, user_.hand_scale, trial.object_size_m);
  Eigen::Vector3d approach_dir = -r_final.col(2);  // how the hand moves in the last part of the reach
  switch (spec.approach) {
    case Approach::kSideWrap:
    case Approach::kTopWrap:
    case Approach::kTopPower:
    case Approach::kTopPrecision: approach_dir = -r_final.col(2); break;  // palm first
    case Approach::kSidePrecision: approach_dir = r_final.col(0); break;  // fingertips first
    case Approach::kUnder: approach_dir = (r_final.col(0) + Eigen::Vector3d::UnitZ()).normalized(); break;
  }
  if (style && style->approach_turn_rad != 0) {
    // Grasps from the side may come down from above; grasps from above may come in from the
    // side (along the hand's distal axis, level).
    const bool from_side = spec.approach == Approach::kSideWrap || spec.approach == Approach::kSidePrecision;
    Eigen::Vector3d level = r_final.col(0) - r_final.col(0).z() * Eigen::Vector3d::UnitZ();
    if (level.norm() < 1e-6) level = Eigen::Vector3d::UnitX();
    approach_dir = turnedTowards(approach_dir, from_side ? Eigen::Vector3d(-Eigen::Vector3d::UnitZ())
                                                         : Eigen::Vector3d(level.normalized()),
                                 style->approach_turn_rad);
  }
  const Eigen::Vector3d p_pre = p_final - (0.08 + 0.04 * u(rng)) * approach_dir;
  const Eigen::Vector3d p_start = Eigen::Vector3d(0.10, -0.25, 0.08) + user_.start_offset_m +
                                  Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.03;
  const Eigen::Quaterniond q_start(
      yawPitchRoll(Eigen::Vector3d(-30 * kDeg + 10 * kDeg * n(rng), 5 * kDeg * n(rng),
                                   5 * kDeg * n(rng))) *
      baseOrientation(Approach::kTopPower));
  const Eigen::Quaterniond q_final(r_final);

  double prepare_end = std::clamp(user_.prepare_end + 0.03 * n(rng), 0.2, 0.5);
  double arrive = std::clamp(user_.approach_end + 0.03 * n(rng), 0.7, 0.92);
  double pregrasp = arrive - 0.2;
  double close_start = arrive - 0.08;
  if (style && style->speed == SpeedProfile::kFastReachSlowClosure) {
    // Arrive at 55-65% of the grasp and close over the rest.
    arrive = 0.55 + 0.1 * std::uniform_real_distribution<double>(0.0, 1.0)(style_rng);
    prepare_end = std::min(prepare_end, arrive - 0.25);
    pregrasp = arrive - 0.15;
    close_start = arrive - 0.1;
  }
  // The reach's own profile (a skewed reach peaks early: minimum jerk of a time warped by
  // sqrt-like 1 - (1 - x)^1.8).
  const auto reach = [&](double x) {
    x = std::clamp(x, 0.0, 1.0);
    if (style && style->speed == SpeedProfile::kSkewedReach) x = 1.0 - std::pow(1.0 - x, 1.8);
    return minimumJerk(x);
  };

  // Tracker: slowly varying position error on each sensor, jitter, and an orientation error
  // on the back-of-hand sensor (it rotates the computed fingertip features).
  const double dt = 1.0 / hal::kGloveRateHz;
  GaussMarkov3 common_err(noise_.common_sigma_m, dt, noise_.correlation_time_s, rng);
  std::vector<GaussMarkov3> pos_err;
  for (int k = 0; k < hal::kGloveSensors; ++k)
    pos_err.emplace_back(noise_.sensor_sigma_m * user_.sensor_noise_scale[static_cast<size_t>(k)], dt,
                         noise_.correlation_time_s, rng);
  GaussMarkov3 rot_err(noise_.orientation_sigma_rad, dt, noise_.correlation_time_s, rng);

  const int frames = static_cast<int>(std::lround(trial.duration_s * hal::kGloveRateHz)) + 1;
  std::normal_distribution<double> time_jitter(0.0, std::max(user_.timing.time_jitter_s, 1e-12));
  std::uniform_real_distribution<double> lost(0.0, 1.0);
  for (int i = 0; i < frames; ++i) {
    // When this sample is taken: on the 30 Hz grid, or jittered around it (never by more than
    // 0.35 periods, so the order stays; the first sample defines time 0).
    double t_s = i * dt;
    double tau = static_cast<double>(i) / (frames - 1);
    if (user_.timing.time_jitter_s > 0 && i > 0) {
      t_s += std::clamp(time_jitter(style_rng), -0.35 * dt, 0.35 * dt);
      tau = std::clamp(t_s / ((frames - 1) * dt), 0.0, 1.0);
    }
    if (pause > 0) tau = hesitationPhase(tau, style->hesitation_phase, pause);
    // Arm: minimum-jerk to the pre-grasp point (orientation arriving there), then in.
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
    if (tau < pregrasp) {
      const double s = reach(tau / pregrasp);
      p = p_start + s * (p_pre - p_start);
      q = q_start.slerp(s, q_final);
    } else {
      const double s = reach((tau - pregrasp) / (arrive - pregrasp));
      p = p_pre + s * (p_final - p_pre);
      q = q_final;
    }
    // Hand: prepare, hold the preshape through the approach, close.
    HandPosture posture;
    if (tau < prepare_end)
      posture = interpolate(relaxed, preshape, minimumJerk(tau / prepare_end));
    else if (tau < close_start)
      posture = preshape;
    else
      posture = interpolate(preshape, final_posture,
                            minimumJerk((tau - close_start) / (1.0 - close_start)));
    const FingertipPositions tips = fingertips(user_.geometry, posture);
    const Eigen::Matrix3d r = q.toRotationMatrix();
    const Eigen::Vector3d world[4] = {p, p + r * tips.thumb_m, p + r * tips.index_m,
                                      p + r * tips.little_m};

    hal::GloveReading reading{};
    reading.time_us = static_cast<uint64_t>(std::llround(t_s * 1e6));
    std::normal_distribution<double> jitter(0.0, noise_.position_jitter_m);
    const Eigen::Vector3d common = common_err.step(rng);
    for (int k = 0; k < hal::kGloveSensors; ++k) {
      const double own = user_.sensor_noise_scale[static_cast<size_t>(k)];
      const Eigen::Vector3d measured = world[k] + common + pos_err[static_cast<size_t>(k)].step(rng) +
                                       own * Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
      // Fingertip sensors report the hand's orientation (only their position is used).
      Eigen::Quaterniond qm = q;
      if (k == 0) {
        const Eigen::Vector3d e = rot_err.step(rng);
        if (e.norm() > 0) qm = Eigen::Quaterniond(Eigen::AngleAxisd(e.norm(), e.normalized())) * q;
      }
      qm.normalize();
      auto& s = reading.sensor[k];
      for (int a = 0; a < 3; ++a) s.position_m[a] = measured(a);
      s.quaternion[0] = qm.w();
      s.quaternion[1] = qm.x();
      s.quaternion[2] = qm.y();
      s.quaternion[3] = qm.z();
    }
    // A lost sample (never the first or the last): the tracker moved on, the host never got it.
    if (user_.timing.drop_probability > 0 && i > 0 && i + 1 < frames &&
        lost(style_rng) < user_.timing.drop_probability)
      continue;
    trial.frames.push_back(reading);
  }
  return trial;
}

}  // namespace apprentice::sim
