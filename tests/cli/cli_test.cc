// The apprentice command line as a user meets it: one-line errors and non-zero exit codes on
// bad arguments, and the demo's JSON keys.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/files.h"
#include <google/protobuf/struct.pb.h>

namespace {

struct Result {
  int status;
  std::string out;
};

Result run(const std::string& args) {
  const char* dir = std::getenv("APPRENTICE_BUILD_DIR");
  const std::string cmd = std::string(dir ? dir : ".") + "/bin/apprentice " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) out.append(buf, n);
  int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

TEST(Cli, BadArgumentsGiveOneLineAndNonZeroExit) {
  for (const std::string args : {"move --joints 1,2,3", "move --joints a,b,c,d,e,f", "move --pose 1,2",
                                 "grip --force 500 close", "telemetry --rate 7",
                                 "place --object nothing --x 0 --y 0 --link tcp://127.0.0.1:1"}) {
    const Result r = run(args);
    EXPECT_NE(r.status, 0) << args << ": " << r.out;
    EXPECT_EQ(r.out.rfind("apprentice: error: ", 0), 0u) << args << ": " << r.out;
    EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << args << ": " << r.out;
  }
}

TEST(Cli, BadLinkUrlNamesIt) {
  const Result r = run("status --link udp://x:1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("udp://x:1"), std::string::npos) << r.out;
}

TEST(Cli, DemoJsonHasTheScriptedKeys) {
  const Result r = run("demo --speedup 2 --json");  // paced: robust on a busy machine
  ASSERT_EQ(r.status, 0) << r.out;
  google::protobuf::Struct s;
  apprentice::parseJson(r.out, s, "demo output");
  EXPECT_TRUE(s.fields().at("success").bool_value());
  EXPECT_LT(s.fields().at("position_error_m").number_value(), 0.01);
  EXPECT_LT(s.fields().at("orientation_error_deg").number_value(), 5.0);
}

}  // namespace
