// The apprentice command line as a user meets it: one-line errors and non-zero exit codes on
// bad arguments, the demo's JSON keys (tests/cli/report_keys/demo.txt), camera snap and calibrate.
#include <gtest/gtest.h>

#include <string>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <google/protobuf/struct.pb.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/files.h"
#include "tests/cli/report_keys.h"
#include "tests/cli/run_cli.h"

namespace {

using apprentice::test::expectRefusedInOneLine;
using apprentice::test::runCli;

TEST(Cli, BadArgumentsGiveOneLineAndNonZeroExit) {
  for (const std::string args : {"move --joints 1,2,3", "move --joints a,b,c,d,e,f", "move --pose 1,2",
                                 "grip --force 500 close", "telemetry --rate 7",
                                 "place --object nothing --x 0 --y 0 --link tcp://127.0.0.1:1"}) {
    expectRefusedInOneLine(args);
  }
}

TEST(Cli, BadPerceptionOptionsAreRefusedBeforeARobotStarts) {
  const struct {
    std::string args, names;
  } cases[] = {
      {"task eval-robot --perception lidar", "lidar"},
      {"task run --task none.json --perception sonar", "sonar"},
      {"pick --object box --perception x", "--perception"},
      {"place --object box --x -0.4 --y 0 --perception y", "--perception"},
      {"task eval-robot --models /nonexistent/models", "/nonexistent/models"},
      {"task run --task none.json --calibration /nonexistent/cal.json", "--calibration"},
      {"pick --object box --models /nonexistent/models", "--models"},
      {"task eval-robot --perception ground-truth --models /tmp", "--perception vision"},
      {"task eval-robot --link tcp://127.0.0.1:1 --sim tcp://127.0.0.1:2", "--perception ground-truth"},
      {"place --object box --x -0.4 --y 0 --link tcp://127.0.0.1:1", "--calibration and --models"},
  };
  for (const auto& c : cases) expectRefusedInOneLine(c.args, c.names);
}

TEST(Cli, BadLinkUrlNamesIt) {
  const auto r = runCli("status --link udp://x:1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("udp://x:1"), std::string::npos) << r.err;
}

TEST(Cli, DemoJsonHasTheScriptedKeys) {
  const auto r = runCli("demo --speedup 2 --json");  // paced: robust on a busy machine
  ASSERT_EQ(r.status, 0) << r.err;
  google::protobuf::Struct s;
  apprentice::parseJson(r.out, s, "demo output");
  EXPECT_TRUE(s.fields().at("success").bool_value());
  EXPECT_EQ(s.fields().at("perception").string_value(), "vision");
  EXPECT_LT(s.fields().at("perceived_error_m").number_value(), 0.005);
  EXPECT_LT(s.fields().at("position_error_m").number_value(), 0.01);
  EXPECT_LT(s.fields().at("orientation_error_deg").number_value(), 5.0);
  const auto keys = apprentice::test::keyPaths(r.out);
  const auto want = apprentice::test::expectedKeyPaths("demo");
  EXPECT_EQ(keys, want) << "not printed any more:\n"
                        << apprentice::test::missingFrom(want, keys) << "not printed before:\n"
                        << apprentice::test::missingFrom(keys, want);
}

TEST(Cli, CameraSnapWritesTheSimulatedCamerasFrames) {
  const std::string dir = ::testing::TempDir() + "/apprentice_snap_" + std::to_string(::getpid());
  for (const std::string camera : {"scene", "wrist"}) {
    const std::string out = dir + "_" + camera + ".png";
    const auto r = runCli("camera snap --camera " + camera + " --out " + out + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    google::protobuf::Struct s;
    apprentice::parseJson(r.out, s, "camera snap output");
    EXPECT_EQ(s.fields().at("camera").string_value(), camera);
    EXPECT_EQ(s.fields().at("width").number_value(), 640);
    EXPECT_EQ(s.fields().at("height").number_value(), 480);
    const cv::Mat image = cv::imread(out, cv::IMREAD_COLOR);
    ASSERT_EQ(image.cols, 640) << out;
    // The demo's red box is in the scene camera's view.
    if (camera == "scene") {
      cv::Mat red;
      cv::inRange(image, cv::Scalar(0, 0, 120), cv::Scalar(90, 90, 255), red);
      EXPECT_GT(cv::countNonZero(red), 500);
    }
    std::remove(out.c_str());
  }
  for (const std::string& args : {"camera snap --camera ceiling --out " + dir + ".png",
                                 "camera snap --source /nonexistent/video.avi --out " + dir + ".png",
                                 "camera snap --out " + dir + ".unknown-extension"}) {
    const auto r = runCli(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.err.find("apprentice: error: "), std::string::npos) << args << ": " << r.err;
  }
  std::ifstream none(dir + ".png");
  EXPECT_FALSE(none.good()) << "a failed snap wrote a file";
}

TEST(Cli, CameraCalibrateRecoversTheSimulatedSceneCamera) {
  const std::string out = ::testing::TempDir() + "/apprentice_cal_" + std::to_string(::getpid()) + ".json";
  const auto r = runCli("camera calibrate --speedup 0 --out " + out + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  google::protobuf::Struct s;
  apprentice::parseJson(r.out, s, "camera calibrate output");
  EXPECT_TRUE(s.fields().at("located").bool_value());
  ASSERT_TRUE(s.fields().at("truth_known").bool_value());
  EXPECT_GE(s.fields().at("views_found").number_value(), 8);
  EXPECT_LT(s.fields().at("rms_reprojection_px").number_value(), 0.2);
  EXPECT_LT(s.fields().at("truth_position_error_m").number_value(), 0.003);
  EXPECT_LT(s.fields().at("truth_rotation_error_deg").number_value(), 0.2);
  EXPECT_LT(s.fields().at("truth_focal_error").number_value(), 0.005);
  EXPECT_LT(s.fields().at("truth_principal_point_error_px").number_value(), 2.0);
  std::ifstream file(out);
  EXPECT_TRUE(file.good());
  std::remove(out.c_str());
  for (const std::string& args : {"camera calibrate --board 8x6 --out " + out, "camera calibrate --board 9 --out " + out,
                                 "camera calibrate --views 1 --speedup 0 --out " + out,
                                 "camera calibrate --board-at 1,2 --out " + out,
                                 "camera calibrate --images /nonexistent/folder --out " + out}) {
    const auto bad = runCli(args);
    EXPECT_NE(bad.status, 0) << args;
    EXPECT_EQ(bad.err.rfind("apprentice: error: ", 0), 0u) << args << ": " << bad.err;
  }
  std::ifstream none(out);
  EXPECT_FALSE(none.good()) << "a failed calibration wrote a file";
}

TEST(Cli, TeachObjectsThenPerceiveFindsTheDemoObjectsWhereTheyStand) {
  const std::string base = ::testing::TempDir() + "/apprentice_teach_" + std::to_string(::getpid());
  const auto cal = runCli("camera calibrate --speedup 0 --out " + base + "_cal.json");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const auto taught = runCli("teach objects --speedup 0 --calibration " + base + "_cal.json --out " + base +
                             "_models --json");
  ASSERT_EQ(taught.status, 0) << taught.err;
  google::protobuf::Struct t;
  apprentice::parseJson(taught.out, t, "teach objects output");
  // The box and the block; the can shows the camera little more than its plain lid.
  EXPECT_GE(t.fields().at("objects").list_value().values_size(), 2);
  const auto seen = runCli("perceive --speedup 0 --calibration " + base + "_cal.json --models " + base +
                           "_models --json");
  ASSERT_EQ(seen.status, 0) << seen.err;
  google::protobuf::Struct s;
  apprentice::parseJson(seen.out, s, "perceive output");
  // The demo scene: the box at (-0.50, -0.20) turned 0.2 rad, the block at (-0.60, 0.05).
  int found = 0;
  for (const auto& v : s.fields().at("objects").list_value().values()) {
    const auto& o = v.struct_value().fields();
    const std::string name = o.at("name").string_value();
    if (name == "box") {
      ++found;
      EXPECT_NEAR(o.at("x").number_value(), -0.50, 0.005);
      EXPECT_NEAR(o.at("y").number_value(), -0.20, 0.005);
      EXPECT_NEAR(std::remainder(o.at("theta_deg").number_value() - 11.459, 180.0), 0.0, 3.0);
    } else if (name == "block") {
      ++found;
      EXPECT_NEAR(o.at("x").number_value(), -0.60, 0.005);
      EXPECT_NEAR(o.at("y").number_value(), 0.05, 0.005);
    }
  }
  EXPECT_EQ(found, 2) << seen.out;
  const auto bad = runCli("perceive --speedup 0 --models /nonexistent/models");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.err.find("/nonexistent/models"), std::string::npos) << bad.err;
  std::filesystem::remove_all(base + "_models");
  std::remove((base + "_cal.json").c_str());
}

}  // namespace
