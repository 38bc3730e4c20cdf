// apprentice: the host command line. Subcommands come from host/cli/*_commands.cc.
#include <cstdio>
#include <sstream>
#include <string>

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

namespace {

// An error as the one line the command prints: a message that spans lines (a JSON parser's
// with a caret under the fault, OpenCV's) has its lines joined, and lines of only a caret go.
std::string oneLine(const std::string& message) {
  std::istringstream in(message);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const auto last = line.find_last_not_of(" \t\r");
    line = line.substr(first, last - first + 1);
    if (line == "^") continue;
    out += (out.empty() ? "" : " ") + line;
  }
  return out;
}

}  // namespace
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
    std::fprintf(stderr, "apprentice: error: %s\n", apprentice::cli::oneLine(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apprentice: error: %s\n", apprentice::cli::oneLine(e.what()).c_str());
    return 1;
  }
  return 0;
}
