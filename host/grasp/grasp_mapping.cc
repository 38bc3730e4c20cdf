#include "host/grasp/grasp_mapping.h"

#include <vector>

#include "common/error.h"
#include "common/files.h"
#include "host/grasp/grasp_mapping_data.h"
#include "host/grasp/grasp_type.h"

namespace apprentice::grasp {

void validateGraspMapping(const GraspMappingTable& table, const std::string& where) {
  std::vector<int> seen(graspTypeNames().size(), 0);
  for (int i = 0; i < table.entries_size(); ++i) {
    const auto& e = table.entries(i);
    const std::string at = where + ": entries[" + std::to_string(i) + "]";
    ++seen[static_cast<size_t>(graspTypeIndex(e.human_grasp(), at))];
    if (e.barrett().empty() || e.robonaut().empty() || e.parallel_jaw().empty())
      throw Error(at + " (" + e.human_grasp() + ") lacks a barrett, robonaut or parallel_jaw grasp");
  }
  for (size_t g = 0; g < seen.size(); ++g)
    if (seen[g] != 1)
      throw Error(where + ": grasp type '" + graspTypeNames()[g] + "' appears " +
                  std::to_string(seen[g]) + " times, expected once");
}

const GraspMappingTable& defaultGraspMapping() {
  static const GraspMappingTable table = [] {
    GraspMappingTable t;
    parseJson(kGraspMappingJson, t, "built-in grasp_mapping.json");
    validateGraspMapping(t, "built-in grasp_mapping.json");
    return t;
  }();
  return table;
}

GraspMappingTable loadGraspMapping(const std::string& path) {
  GraspMappingTable t;
  readJsonFile(path, t);
  validateGraspMapping(t, path);
  return t;
}

const GraspMappingEntry& robotGraspFor(const GraspMappingTable& table, const std::string& g) {
  for (const auto& e : table.entries())
    if (e.human_grasp() == g) return e;
  throw Error("grasp mapping has no entry for '" + g + "'");
}

}  // namespace apprentice::grasp
