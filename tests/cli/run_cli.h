// Runs the apprentice command line as a user does, for the tests of its commands.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace apprentice::test {

/// What a command printed and its exit status.
struct CliResult {
  int status = -1;  ///< exit status (-1: it did not exit)
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs $APPRENTICE_BUILD_DIR/bin/apprentice with args (shell words).
inline CliResult runCli(const std::string& args) {
  const char* dir = std::getenv("APPRENTICE_BUILD_DIR");
  // Per process: ctest runs a file's tests in parallel processes.
  const std::string base = ::testing::TempDir() + "/apprentice_cli_" + std::to_string(::getpid());
  const int st = std::system((std::string(dir ? dir : ".") + "/bin/apprentice " + args + " > " + base +
                              ".out 2> " + base + ".err").c_str());
  auto slurp = [](const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(base + ".out"), slurp(base + ".err")};
}

}  // namespace apprentice::test
