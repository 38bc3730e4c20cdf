// What a simulated person is to demonstrate (`teach record --script S.json`): the scene and
// the moves, {"scene": FILE or an inline scene, "moves": [{"object", "x", "y", "theta_deg"
// [, "grasp"]}, ...]}. The robot is not told the moves; only the person reads them.
#pragma once
#include <string>
#include <vector>

#include "proto/sim.pb.h"

namespace apprentice::teaching {

struct TeachingScript {
  sim::Scene scene;
  std::vector<sim::DemonstrationMove> moves;
};

/// Parses a script; a scene given as a path is read relative to base_dir. Checks what the
/// host can (keys, at least one move, known objects, finite numbers, the grasp types' names
/// are left to the person); throws apprentice::Error prefixed by `where` naming the field.
TeachingScript scriptFromJson(const std::string& text, const std::string& where, const std::string& base_dir);
/// Reads a script file (scriptFromJson, paths relative to the file's folder).
TeachingScript loadScript(const std::string& path);

}  // namespace apprentice::teaching
