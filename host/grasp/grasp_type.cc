#include "host/grasp/grasp_type.h"

#include <algorithm>
#include <sstream>

#include "common/error.h"

namespace apprentice::grasp {

const std::vector<std::string>& graspTypeNames() {
  static const std::vector<std::string> names = {
      "large_diameter", "small_diameter",     "medium_wrap",  "abducted_thumb",
      "light_tool",     "four_finger_thumb",  "three_finger_thumb",
      "power_sphere",   "precision_disc",     "platform"};
  return names;
}

int graspTypeIndex(const std::string& name, const std::string& where) {
  const auto& n = graspTypeNames();
  const auto it = std::find(n.begin(), n.end(), name);
  if (it == n.end()) {
    std::string all;
    for (const auto& s : n) all += (all.empty() ? "" : ", ") + s;
    throw Error((where.empty() ? "" : where + ": ") + "unknown grasp type '" + name +
                "' (known: " + all + ")");
  }
  return static_cast<int>(it - n.begin());
}

std::vector<std::string> parseGraspList(const std::string& text) {
  if (text == "all") return graspTypeNames();
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw Error("empty grasp name in list '" + text + "'");
    graspTypeIndex(item, "--grasps");
    if (std::find(out.begin(), out.end(), item) != out.end())
      throw Error("--grasps: '" + item + "' listed twice");
    out.push_back(item);
  }
  if (out.empty()) throw Error("--grasps: no grasp types in '" + text + "'");
  return out;
}

}  // namespace apprentice::grasp
