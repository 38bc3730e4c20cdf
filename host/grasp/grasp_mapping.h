// The fixed mapping of human grasps to robot grasp controllers (thesis 4.4.2, Table 4.1),
// extended with the simulated robot's parallel-jaw gripper. The table is data: the default is
// host/grasp/grasp_mapping.json compiled into the library, and a replacement can be loaded
// from a JSON file of the same GraspMappingTable shape.
#pragma once
#include <string>

#include "proto/grasp.pb.h"

namespace apprentice::grasp {

/// The built-in table (grasp_mapping.json), validated.
const GraspMappingTable& defaultGraspMapping();

/// Reads a GraspMappingTable JSON file and validates it.
GraspMappingTable loadGraspMapping(const std::string& path);

/// Throws Error, prefixed by where, unless every one of the ten human grasp types appears
/// exactly once with a non-empty controller for every robot hand.
void validateGraspMapping(const GraspMappingTable& table, const std::string& where);

/// The row for a human grasp type; throws Error if absent.
const GraspMappingEntry& robotGraspFor(const GraspMappingTable& table,
                                       const std::string& human_grasp);

}  // namespace apprentice::grasp
