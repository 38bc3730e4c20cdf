// How CLI areas add their subcommands: each host/cli/<area>_commands.cc defines one static
// CommandRegistrar; main() calls every registered function on the root CLI::App.
#pragma once
#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

namespace apprentice::cli {

using AddCommands = std::function<void(CLI::App& root)>;

/// All registered areas, in registration order.
std::vector<AddCommands>& registry();

/// Adds an area's commands at static-initialization time.
struct CommandRegistrar {
  explicit CommandRegistrar(AddCommands add) { registry().push_back(std::move(add)); }
};

/// The subcommand `name` of parent, created (requiring a subcommand of its own) if no area
/// has added it yet: for groups several areas share, such as `bench`.
CLI::App* subcommandGroup(CLI::App& parent, const std::string& name, const std::string& help);

/// The help of the `grasp` group, to which grasp_commands.cc, grasp_quality_command.cc and
/// grasp_map_commands.cc add.
inline constexpr const char* kGraspHelp =
    "grasps: recognition from the data glove (thesis 4.3), grasp quality (4.4.4.1), the neural "
    "grasp mapping to robot hands (4.1.2)";

}  // namespace apprentice::cli
