// The `apprentice vision` commands end to end: good runs produce the documented JSON, bad
// input gives one error line and exit status 1, never a crash.
#include <algorithm>
#include <cstdlib>
#include <sys/wait.h>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>

namespace {

const std::string kData = "/usr/share/doc/opencv-doc/examples/data/";

std::string binary() {
  const char* d = std::getenv("APPRENTICE_BUILD_DIR");
  for (const std::string& p : {std::string(d ? d : "") + "/bin/apprentice", std::string(d ? d : "") + "/host/cli/apprentice"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

struct CliRun { int status; std::string out, err; };

CliRun run(const std::string& args) {
  const std::string dir = ::testing::TempDir();
  // Per process: ctest runs the tests of this file in parallel processes.
  const std::string id = std::to_string(::getpid());
  const std::string out = dir + "/vision_cli_out_" + id + ".txt", err = dir + "/vision_cli_err_" + id + ".txt";
  const int rc = std::system((binary() + " " + args + " > " + out + " 2> " + err).c_str());
  auto slurp = [](const std::string& p) { std::ifstream f(p); std::stringstream s; s << f.rdbuf(); return s.str(); };
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
}

void expectCleanError(const CliRun& r, const std::string& needle) {
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("apprentice: error:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

class vision_cli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (binary().empty()) GTEST_SKIP() << "apprentice binary not built";
  }
  std::string tmp(const std::string& n) { return ::testing::TempDir() + "/" + n; }
};

TEST_F(vision_cli, TrainDetectVerifyTheBox) {
  const std::string model = tmp("vision_cli_box.pb");
  CliRun t = run("vision train --image " + kData + "box.png --name box --descriptors gray --clusters 40 --out " + model);
  ASSERT_EQ(t.status, 0) << t.err;
  CliRun d = run("vision detect --model " + model + " --image " + kData + "box_in_scene.png --verify --json --votes " +
              tmp("vision_votes.png") + " --overlay " + tmp("vision_overlay.png"));
  ASSERT_EQ(d.status, 0) << d.err;
  google::protobuf::Struct s;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(d.out, &s).ok()) << d.out;
  const auto& f = s.fields();
  ASSERT_TRUE(f.count("best") && f.count("hypotheses") && f.count("time_ms") && f.count("corners"));
  for (const char* k : {"x", "y", "w", "h", "score"}) EXPECT_TRUE(f.at("best").struct_value().fields().count(k)) << k;
  EXPECT_TRUE(f.at("verification").struct_value().fields().at("recognized").bool_value());
  EXPECT_EQ(f.at("corners").list_value().values_size(), 4);
  EXPECT_FALSE(cv::imread(tmp("vision_votes.png")).empty());
  EXPECT_FALSE(cv::imread(tmp("vision_overlay.png")).empty());
  // Two frames from an image folder, tracked in pixels.
  const std::string frames = tmp("vision_cli_frames");
  std::filesystem::create_directories(frames);
  std::filesystem::copy_file(kData + "box_in_scene.png", frames + "/0.png", std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(kData + "box_in_scene.png", frames + "/1.png", std::filesystem::copy_options::overwrite_existing);
  CliRun w = run("vision watch --model " + model + " --camera " + frames + " --json");
  ASSERT_EQ(w.status, 0) << w.err;
  google::protobuf::Struct ws;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(w.out, &ws).ok()) << w.out;
  const auto& fr = ws.fields().at("frames").list_value();
  ASSERT_EQ(fr.values_size(), 2);
  // A still object: the filtered position stays at the measured one.
  const auto& f1 = fr.values(1).struct_value().fields();
  EXPECT_NEAR(f1.at("filtered").list_value().values(0).number_value(), f1.at("measurement").list_value().values(0).number_value(), 1e-9);
}

TEST_F(vision_cli, BadImagesAndModelsGiveOneLineErrors) {
  const std::string model = tmp("vision_cli_bad.pb");
  expectCleanError(run("vision train --image /nonexistent.png --name x --out " + model), "/nonexistent.png");
  { std::ofstream f(tmp("vision_cli_text.png")); f << "not an image"; }
  expectCleanError(run("vision train --image " + tmp("vision_cli_text.png") + " --name x --out " + model), "not a readable image");
  { std::ofstream f(tmp("vision_cli_empty.png")); }
  expectCleanError(run("vision train --image " + tmp("vision_cli_empty.png") + " --name x --out " + model), "empty");
  cv::imwrite(tmp("vision_cli_1px.png"), cv::Mat(1, 1, CV_8UC3, cv::Scalar(9, 9, 9)));
  expectCleanError(run("vision train --image " + tmp("vision_cli_1px.png") + " --name x --out " + model), "1x1");
  expectCleanError(run("vision train --image " + kData + "box.png --name x --out " + model), "grayscale");
  cv::imwrite(tmp("vision_cli_huge.png"), cv::Mat(10, 9000, CV_8UC3, cv::Scalar(0, 0, 0)));
  expectCleanError(run("vision train --image " + tmp("vision_cli_huge.png") + " --name x --out " + model), "larger than");
  { std::ofstream f(tmp("vision_cli_garbage.pb")); f << "\x08\xff\xff\xff garbage"; }
  expectCleanError(run("vision detect --model " + tmp("vision_cli_garbage.pb") + " --image " + kData + "box.png"), "vision_cli_garbage.pb");
  expectCleanError(run("vision train --image " + kData + "fruits.jpg --name x --descriptors 7q --out " + model), "7q");
  expectCleanError(run("vision watch --model " + tmp("vision_cli_garbage.pb") + " --camera /nonexistent_dir"), "vision_cli_garbage.pb");
  expectCleanError(run("vision learn-object --background " + kData + "fruits.jpg --scene " + kData + "baboon.jpg --out " +
                       tmp("vision_obj.png")), "size");
}

}  // namespace
