#include "host/grasp/grasp_mapping.h"

#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/files.h"
#include "host/grasp/grasp_type.h"

namespace apprentice::grasp {
namespace {

TEST(GraspMappingTest, DefaultTableIsTable41) {
  const GraspMappingTable& t = defaultGraspMapping();
  EXPECT_EQ(t.entries_size(), 10);
  // Table 4.1, row by row.
  const char* rows[10][3] = {
      {"large_diameter", "barrett_wrap", "robonaut_thumb_wrap"},
      {"small_diameter", "barrett_wrap", "robonaut_thumb_wrap"},
      {"medium_wrap", "barrett_wrap", "robonaut_thumb_wrap"},
      {"abducted_thumb", "barrett_wrap", "robonaut_wrap"},
      {"light_tool", "barrett_wrap", "robonaut_wrap"},
      {"four_finger_thumb", "barrett_two_finger_thumb", "robonaut_four_finger"},
      {"three_finger_thumb", "barrett_two_finger_thumb", "robonaut_four_finger"},
      {"power_sphere", "barrett_wrap", "robonaut_wrap"},
      {"precision_disc", "barrett_precision_disc", "robonaut_precision_disc"},
      {"platform", "barrett_wrap", "robonaut_platform"}};
  for (const auto& r : rows) {
    const GraspMappingEntry& e = robotGraspFor(t, r[0]);
    EXPECT_EQ(e.barrett(), r[1]) << r[0];
    EXPECT_EQ(e.robonaut(), r[2]) << r[0];
    EXPECT_EQ(e.parallel_jaw().rfind("parallel_jaw_", 0), 0u) << r[0];
  }
  // The parallel-jaw gripper: power grasps close on the object's body, precision ones pinch.
  EXPECT_EQ(robotGraspFor(t, "large_diameter").parallel_jaw(), "parallel_jaw_power");
  EXPECT_EQ(robotGraspFor(t, "four_finger_thumb").parallel_jaw(), "parallel_jaw_pinch");
  EXPECT_THROW(robotGraspFor(t, "fist"), Error);
}

TEST(GraspMappingTest, InvalidTablesAreRejected) {
  GraspMappingTable t = defaultGraspMapping();
  t.mutable_entries()->RemoveLast();
  EXPECT_THROW(validateGraspMapping(t, "t"), Error);  // platform missing
  t = defaultGraspMapping();
  *t.add_entries() = t.entries(0);
  EXPECT_THROW(validateGraspMapping(t, "t"), Error);  // duplicate
  t = defaultGraspMapping();
  t.mutable_entries(2)->set_human_grasp("fist");
  EXPECT_THROW(validateGraspMapping(t, "t"), Error);
  t = defaultGraspMapping();
  t.mutable_entries(4)->clear_parallel_jaw();
  EXPECT_THROW(validateGraspMapping(t, "t"), Error);
}

TEST(GraspMappingTest, TablesLoadFromJsonFiles) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("grasp_map_" + std::to_string(::getpid()) + ".json")).string();
  GraspMappingTable t = defaultGraspMapping();
  t.mutable_entries(0)->set_parallel_jaw("parallel_jaw_custom");
  writeJsonFile(path, t);
  EXPECT_EQ(robotGraspFor(loadGraspMapping(path), "large_diameter").parallel_jaw(),
            "parallel_jaw_custom");
  writeFileAtomic(path, "{\"entries\": [{\"human_grasp\": \"large_diameter\"}]}");
  EXPECT_THROW(loadGraspMapping(path), Error);
  writeFileAtomic(path, "{\"entries\": [");
  EXPECT_THROW(loadGraspMapping(path), Error);
  std::filesystem::remove(path);
}

TEST(GraspTypeTest, NamesAndLists) {
  EXPECT_EQ(graspTypeNames().size(), 10u);
  EXPECT_EQ(graspTypeIndex("platform"), 9);
  EXPECT_THROW(graspTypeIndex("fist"), Error);
  EXPECT_EQ(parseGraspList("all").size(), 10u);
  EXPECT_EQ(parseGraspList("platform,light_tool"),
            (std::vector<std::string>{"platform", "light_tool"}));
  EXPECT_THROW(parseGraspList("platform,platform"), Error);
  EXPECT_THROW(parseGraspList("platform,,light_tool"), Error);
  EXPECT_THROW(parseGraspList("fist"), Error);
}

}  // namespace
}  // namespace apprentice::grasp
