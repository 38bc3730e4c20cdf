// The ten human grasp types the recognizers distinguish (thesis fig. 4.15: Cutkosky's
// taxonomy less the six types the glove cannot tell apart).
#pragma once
#include <string>
#include <vector>

namespace apprentice::grasp {

/// The grasp type names in Cutkosky order: large_diameter, small_diameter, medium_wrap,
/// abducted_thumb, light_tool, four_finger_thumb, three_finger_thumb, power_sphere,
/// precision_disc, platform.
const std::vector<std::string>& graspTypeNames();

/// Position of `name` in graspTypeNames(); throws Error naming it and `where` if unknown.
int graspTypeIndex(const std::string& name, const std::string& where = "");

/// Parses "all" or a comma-separated list of grasp names (order kept, duplicates rejected).
std::vector<std::string> parseGraspList(const std::string& text);

}  // namespace apprentice::grasp
