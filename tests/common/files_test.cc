#include "common/files.h"

#include <gtest/gtest.h>
#include <google/protobuf/struct.pb.h>

#include <cstdlib>
#include <filesystem>

#include "common/error.h"
#include "host/common/json_out.h"

namespace apprentice {
namespace {

std::string tempDir() {
  char tmpl[] = "/tmp/apprentice-files-XXXXXX";
  return mkdtemp(tmpl);
}

TEST(Files, AtomicWriteReplacesAndLeavesNoTemp) {
  const std::string d = tempDir();
  writeFileAtomic(d + "/a.txt", "one");
  writeFileAtomic(d + "/a.txt", "two");
  EXPECT_EQ(readFile(d + "/a.txt"), "two");
  EXPECT_FALSE(std::filesystem::exists(d + "/a.txt.tmp"));
  std::filesystem::remove_all(d);
}

TEST(Files, MissingFileNamesThePath) {
  try {
    readFile("/nonexistent/x.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.json"), std::string::npos);
  }
}

TEST(Files, WriteIntoMissingDirectoryThrows) {
  EXPECT_THROW(writeFileAtomic("/nonexistent/dir/x", "y"), Error);
}

TEST(Files, MalformedJsonIsRefusedWithWhere) {
  google::protobuf::Struct s;
  try {
    parseJson("{\"a\": [1, 2", s, "demo.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("demo.json: ", 0), 0u);
  }
}

TEST(JsonOut, PrintsNullsAndNesting) {
  json::Object o;
  json::set(o, "x", json::null());
  json::set(o, "v", json::numbers({1.5, 2}));
  const std::string t = json::print(o, false);
  EXPECT_NE(t.find("\"x\":null"), std::string::npos) << t;
  EXPECT_NE(t.find("\"v\":[1.5,2]"), std::string::npos) << t;
}

}  // namespace
}  // namespace apprentice
