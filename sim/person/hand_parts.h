// The demonstrating person's hand and forearm as the cameras see them: simple solids posed
// from the hand's pose and its fingertips.
#pragma once
#include <vector>

#include <Eigen/Geometry>

#include "sim/human_hand/human_hand.h"
#include "sim/robot/pose_conversions.h"
#include "sim/robot/sim_world.h"

namespace apprentice::sim {

/// The visible hand: a palm box under the back-of-hand sensor (hand frame of human_hand.h),
/// five fingers as thin cylinders from their bases to their fingertips (the middle and ring
/// fingers between the index and the little finger), and a forearm cylinder from the wrist
/// back towards the shoulder. base_from_hand is the back-of-hand sensor's pose, the
/// fingertips are in the hand frame, all in the base frame's metres.
std::vector<VisualPart> handParts(const Eigen::Isometry3d& base_from_hand, const HandGeometry& geometry,
                                  const FingertipPositions& tips, const Eigen::Vector3d& shoulder_m);

}  // namespace apprentice::sim
