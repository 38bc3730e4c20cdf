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

/// Runs args and expects them refused the way every command refuses bad input: a non-zero exit,
/// nothing on stdout, one line on stderr that starts "apprentice: error: " and names `names`.
inline void expectRefusedInOneLine(const std::string& args, const std::string& names = "") {
  const CliResult r = runCli(args);
  EXPECT_NE(r.status, 0) << args << ": " << r.err;
  EXPECT_EQ(r.err.rfind("apprentice: error: ", 0), 0u) << args << ": " << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": " << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos) << args << ": '" << names << "' not in " << r.err;
  EXPECT_EQ(r.out, "") << args;
}

}  // namespace apprentice::test
