// camera calibrate --camera wrist as a user runs it on the simulated robot: the intrinsics and,
// by hand-eye calibration with the board lying on the table, the camera's place on the flange,
// checked against the simulator's true camera; bad input is one line and writes nothing. And
// the wrist camera's second look before a grasp (demo --wrist-refine).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <google/protobuf/struct.pb.h>

#include "common/files.h"
#include "tests/cli/run_cli.h"

namespace {

using apprentice::test::expectRefusedInOneLine;
using apprentice::test::runCli;

TEST(CameraCli, WristCalibrationFindsTheCamerasPlaceOnTheFlange) {
  const std::string out = ::testing::TempDir() + "/apprentice_wrist_cal_" + std::to_string(::getpid()) + ".json";
  const auto r = runCli("camera calibrate --camera wrist --speedup 0 --out " + out + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  google::protobuf::Struct s;
  apprentice::parseJson(r.out, s, "camera calibrate output");
  const auto& f = s.fields();
  EXPECT_TRUE(f.at("on_flange").bool_value());
  EXPECT_FALSE(f.at("located").bool_value());
  ASSERT_TRUE(f.at("truth_known").bool_value());
  EXPECT_GE(f.at("views_found").number_value(), 8);
  EXPECT_EQ(f.at("hand_eye_poses").number_value(), 14);
  EXPECT_GE(f.at("hand_eye_views").number_value(), 12);
  EXPECT_LT(f.at("truth_focal_error").number_value(), 0.005);
  // The camera sits 6.5 cm beside the palm: pairing the wrong pose with a frame, the TCP for
  // the flange or a board that moved is off by centimetres; the procedure gets a fraction of a
  // millimetre (0.19 mm, 0.021 deg when measured).
  EXPECT_LT(f.at("truth_flange_position_error_m").number_value(), 0.001);
  EXPECT_LT(f.at("truth_flange_rotation_error_deg").number_value(), 0.1);
  EXPECT_LT(f.at("hand_eye_position_spread_m").number_value(), 0.0005);
  // The file holds both the intrinsics and the pose on the flange.
  google::protobuf::Struct file;
  apprentice::readJsonStruct(out, file);
  EXPECT_TRUE(file.fields().count("flange_from_camera")) << r.out;
  EXPECT_TRUE(file.fields().count("intrinsics"));
  std::remove(out.c_str());
}

TEST(CameraCli, BadWristCalibrationInputIsOneLineAndWritesNothing) {
  const std::string out = ::testing::TempDir() + "/apprentice_wrist_bad_" + std::to_string(::getpid()) + ".json";
  const struct {
    std::string args, names;
  } cases[] = {
      {"camera calibrate --camera wrist --hand-eye-views 2 --out " + out, "4 to 40 views"},
      // Out of the arm's reach: the first view cannot be reached.
      {"camera calibrate --camera wrist --speedup 0 --board-at 1.5,1.5,0 --out " + out, "hand-eye view 1"},
  };
  for (const auto& c : cases) {
    expectRefusedInOneLine(c.args, c.names);
    std::ifstream none(out);
    EXPECT_FALSE(none.good()) << c.args << ": a failed calibration wrote a file";
  }
}

TEST(CameraCli, TheDemoRefinedByTheWristCameraSeesTheBoxWhereItStands) {
  const auto r = runCli("demo --speedup 0 --wrist-refine --json");
  ASSERT_EQ(r.status, 0) << r.err;
  google::protobuf::Struct s;
  apprentice::parseJson(r.out, s, "demo output");
  const auto& f = s.fields();
  EXPECT_TRUE(f.at("success").bool_value());
  EXPECT_TRUE(f.at("wrist_refine").bool_value());
  // The wrist camera found the box (learned by the scene camera) and the pick took its pose:
  // a wrong flange pose or calibration would put it centimetres off, and it would not be used.
  ASSERT_TRUE(f.count("wrist_perceived_error_m")) << r.out;
  EXPECT_LT(f.at("wrist_perceived_error_m").number_value(), 0.002);
  EXPECT_LT(f.at("wrist_perceived_heading_error_deg").number_value(), 1.0);
  EXPECT_EQ(f.at("wrist_used").number_value(), 1);
  EXPECT_EQ(f.at("perceived_error_m").number_value(), f.at("wrist_perceived_error_m").number_value());
  EXPECT_LT(f.at("scene_perceived_error_m").number_value(), 0.002);
}

TEST(CameraCli, BadWristRefineOptionsAreRefusedBeforeARobotStarts) {
  const struct {
    std::string args, names;
  } cases[] = {
      {"demo --perception ground-truth --wrist-refine", "--wrist-refine is for --perception vision"},
      {"place --object box --x -0.4 --y 0 --wrist-calibration /nonexistent/wrist.json", "--wrist-refine"},
      {"pick --object box --wrist-refine --wrist-calibration /nonexistent/wrist.json", "--wrist-calibration"},
  };
  for (const auto& c : cases) expectRefusedInOneLine(c.args, c.names);
}

}  // namespace
