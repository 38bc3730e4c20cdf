#include "host/grasp/recording.h"

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/files.h"
#include "sim/human_hand/glove_recording.h"

namespace apprentice::grasp {
namespace {

GloveRecording good() {
  return sim::synthesizeRecordings(7, {"medium_wrap"}, 0, 1).at(0);
}

void expectError(const GloveRecording& r, const std::string& needle) {
  try {
    validateRecording(r, "rec.pb");
    FAIL() << "accepted a bad recording (" << needle << ")";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rec.pb"), std::string::npos) << e.what();
  }
}

TEST(RecordingTest, EmulatedRecordingsAreValid) {
  const GloveRecording r = good();
  EXPECT_NO_THROW(validateRecording(r, "rec", true));
  EXPECT_EQ(r.grasp(), "medium_wrap");
  EXPECT_EQ(r.user(), "user7");
  EXPECT_DOUBLE_EQ(r.rate_hz(), 30.0);
}

TEST(RecordingTest, BadRecordingsGiveClearErrors) {
  GloveRecording r = good();
  r.mutable_frames(3)->mutable_sensors()->RemoveLast();
  expectError(r, "has 3 sensors, expected 4");

  r = good();
  r.mutable_frames(5)->mutable_sensors(2)->set_y_m(std::nan(""));
  expectError(r, "NaN");

  r = good();
  r.clear_frames();
  expectError(r, "no frames");

  r = good();
  r.mutable_frames()->DeleteSubrange(5, r.frames_size() - 5);
  expectError(r, "too short");

  r = good();
  r.set_grasp("power_grip");
  expectError(r, "unknown grasp type 'power_grip'");

  r = good();
  r.mutable_frames(4)->set_time_us(r.frames(3).time_us());
  expectError(r, "does not increase");

  r = good();
  r.mutable_frames(2)->mutable_sensors(0)->set_qw(2.0);
  expectError(r, "not a unit quaternion");

  r = good();
  r.set_rate_hz(0);
  expectError(r, "rate_hz");

  r = good();
  r.clear_grasp();
  EXPECT_NO_THROW(validateRecording(r, "rec"));
  EXPECT_THROW(validateRecording(r, "rec", /*require_label=*/true), Error);
}

TEST(RecordingTest, FirstFractionKeepsTheBeginning) {
  const GloveRecording r = good();
  const GloveRecording h = firstFraction(r, 0.5);
  EXPECT_EQ(h.frames_size(), static_cast<int>(std::ceil(0.5 * r.frames_size())));
  EXPECT_EQ(h.frames(0).time_us(), r.frames(0).time_us());
  EXPECT_EQ(firstFraction(r, 1.0).frames_size(), r.frames_size());
  EXPECT_EQ(firstFraction(r, 0.001).frames_size(), kMinPartialFrames);
  EXPECT_THROW(firstFraction(r, 0.0), Error);
  EXPECT_THROW(firstFraction(r, 1.5), Error);
}

TEST(RecordingTest, FolderReadingChecksLabelsAgainstFolders) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("grasp_rec_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "medium_wrap");
  writeProtoFile((dir / "medium_wrap" / "a.pb").string(), good());
  GloveRecording unlabelled = good();
  unlabelled.clear_grasp();
  writeProtoFile((dir / "medium_wrap" / "b.pb").string(), unlabelled);
  auto recs = readRecordingFolder(dir.string());
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[1].grasp(), "medium_wrap");  // label taken from the folder
  fs::create_directories(dir / "platform");
  writeProtoFile((dir / "platform" / "c.pb").string(), good());
  EXPECT_THROW(readRecordingFolder(dir.string()), Error);  // medium_wrap stored as platform
  fs::remove(dir / "platform" / "c.pb");
  writeFileAtomic((dir / "platform" / "junk.pb").string(), "not a protobuf \xff\xff\xff");
  EXPECT_THROW(readRecordingFolder(dir.string()), Error);
  fs::remove_all(dir);
  EXPECT_THROW(readRecordingFolder(dir.string()), Error);
}

}  // namespace
}  // namespace apprentice::grasp
