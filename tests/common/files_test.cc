#include "common/files.h"

#include <gtest/gtest.h>
#include <google/protobuf/struct.pb.h>

#include <cstdlib>
#include <filesystem>

#include "common/error.h"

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

}  // namespace
}  // namespace apprentice
