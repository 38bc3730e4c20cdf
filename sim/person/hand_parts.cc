#include "sim/person/hand_parts.h"

namespace apprentice::sim {

namespace {

// A cylinder of diameter d from a to b (its z along the segment); nothing if a == b.
void addCylinder(std::vector<VisualPart>& parts, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double d) {
  const Eigen::Vector3d axis = b - a;
  const double length = axis.norm();
  if (length < 1e-6) return;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length).toRotationMatrix();
  pose.translation() = (a + b) / 2;
  VisualPart part;
  part.shape = VisualPart::Shape::kCylinder;
  part.size_m[0] = part.size_m[1] = d;
  part.size_m[2] = length;
  part.pose = rigidPoseOf(pose);
  parts.push_back(part);
}

}  // namespace

std::vector<VisualPart> handParts(const Eigen::Isometry3d& base_from_hand, const HandGeometry& g,
                                  const FingertipPositions& tips, const Eigen::Vector3d& shoulder_m) {
  std::vector<VisualPart> parts;
  // The palm: from the wrist to the finger bases, between the little and the index side, a
  // hand's thickness under the back-of-hand sensor.
  const double scale = g.index_segments_m(0) / 0.045;
  const double x0 = -0.035 * scale, x1 = g.index_base_m(0);
  const double y0 = g.little_base_m(1) - 0.008 * scale, y1 = g.index_base_m(1) + 0.008 * scale;
  const double thickness = 0.028 * scale;
  Eigen::Isometry3d palm = base_from_hand;
  palm.translate(Eigen::Vector3d((x0 + x1) / 2, (y0 + y1) / 2, -thickness / 2));
  VisualPart box;
  box.shape = VisualPart::Shape::kBox;
  box.size_m[0] = x1 - x0;
  box.size_m[1] = y1 - y0;
  box.size_m[2] = thickness;
  box.pose = rigidPoseOf(palm);
  parts.push_back(box);

  const auto base = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(base_from_hand * v); };
  const double finger_d = 0.017 * scale;
  addCylinder(parts, base(g.index_base_m), base(tips.index_m), finger_d);
  addCylinder(parts, base(g.little_base_m), base(tips.little_m), finger_d * 0.9);
  for (double f : {1.0 / 3.0, 2.0 / 3.0}) {  // middle, ring
    const Eigen::Vector3d b = (1 - f) * g.index_base_m + f * g.little_base_m + Eigen::Vector3d(0.006, 0, 0) * scale;
    const Eigen::Vector3d t = (1 - f) * tips.index_m + f * tips.little_m + Eigen::Vector3d(0.008, 0, 0) * scale;
    addCylinder(parts, base(b), base(t), finger_d);
  }
  addCylinder(parts, base(g.thumb_base_m), base(tips.thumb_m), finger_d * 1.15);
  // The forearm: from the wrist 26 cm back towards the shoulder.
  const Eigen::Vector3d wrist = base(Eigen::Vector3d(x0, (y0 + y1) / 2, -thickness / 2));
  const Eigen::Vector3d back = shoulder_m - wrist;
  if (back.norm() > 1e-3) addCylinder(parts, wrist, wrist + 0.26 * back.normalized(), 0.06 * scale);
  return parts;
}

}  // namespace apprentice::sim
