// apprentice: the host command line. Subcommands come from host/cli/*_commands.cc.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "host/cli/registry.h"
#include "common/error.h"

namespace apprentice::cli {

std::vector<AddCommands>& registry() {
  static std::vector<AddCommands> r;
  return r;
}

CLI::App* subcommandGroup(CLI::App& parent, const std::string& name, const std::string& help) {
  for (CLI::App* sub : parent.get_subcommands([&](CLI::App* a) { return a->get_name() == name; }))
    return sub;
  CLI::App* sub = parent.add_subcommand(name, help);
  sub->require_subcommand(1);
  return sub;
}

}  // namespace apprentice::cli

int main(int argc, char** argv) {
  CLI::App app{"apprentice: teach a robot a task by showing it (Ekvall 2007)", "apprentice"};
  app.require_subcommand(1);
  for (auto& add : apprentice::cli::registry()) add(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const apprentice::Error& e) {
    std::fprintf(stderr, "apprentice: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apprentice: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
