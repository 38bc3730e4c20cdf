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
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

TEST_F(vision_cli, DetectReportsTheSetUpApartAndTheWarmSearchOnRepeat) {
  const std::string model = tmp("vision_cli_repeat.pb");
  ASSERT_EQ(run("vision train --image " + kData + "box.png --name box --clusters 40 --out " + model).status, 0);
  const std::string detect = "vision detect --model " + model + " --image " + kData + "box_in_scene.png --json";
  auto fields = [](const CliRun& r) {
    google::protobuf::Struct s;
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &s).ok()) << r.out;
    return s.fields();
  };
  CliRun once = run(detect);
  ASSERT_EQ(once.status, 0) << once.err;
  auto f = fields(once);
  EXPECT_GT(f.at("setup_ms").number_value(), 0.0);
  EXPECT_GT(f.at("time_ms").number_value(), 0.0);
  EXPECT_TRUE(f.at("warm_ms").has_null_value());  // one search: nothing warm to report
  CliRun thrice = run(detect + " --repeat 3");
  ASSERT_EQ(thrice.status, 0) << thrice.err;
  f = fields(thrice);
  ASSERT_TRUE(f.at("warm_ms").has_number_value());
  EXPECT_GT(f.at("warm_ms").number_value(), 0.0);
  // The repeats search the same image: the report is the first search's, the same as once.
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(f.at("best"), fields(once).at("best")));
  expectCleanError(run(detect + " --repeat 0"), "--repeat");
}

TEST_F(vision_cli, AGrayscaleTrainingImageGetsIntensityDescriptors) {
  // box.png is one channel; the same picture saved as three equal channels is grayscale too.
  const cv::Mat gray = cv::imread(kData + "box.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(gray.channels(), 1);
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  cv::imwrite(tmp("vision_cli_box_bgr.png"), bgr);
  for (const std::string& image : {kData + "box.png", tmp("vision_cli_box_bgr.png")}) {
    const std::string model = tmp("vision_cli_auto.pb");
    CliRun t = run("vision train --image " + image + " --name box --clusters 40 --json --out " + model);
    ASSERT_EQ(t.status, 0) << image << ": " << t.err;
    google::protobuf::Struct j;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(t.out, &j).ok()) << t.out;
    EXPECT_EQ(j.fields().at("descriptors").string_value(), "gray") << image;
    // The model finds the box in the scene as the explicitly intensity-trained one does.
    CliRun d = run("vision detect --model " + model + " --image " + kData + "box_in_scene.png --verify --json");
    ASSERT_EQ(d.status, 0) << d.err;
    google::protobuf::Struct s;
    ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(d.out, &s).ok()) << d.out;
    EXPECT_TRUE(s.fields().at("verification").struct_value().fields().at("recognized").bool_value()) << image;
  }
  // A colour image keeps the colour default.
  CliRun c = run("vision train --image " + kData + "fruits.jpg --name fruit --json --out " + tmp("vision_cli_fruit.pb"));
  ASSERT_EQ(c.status, 0) << c.err;
  google::protobuf::Struct j;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(c.out, &j).ok()) << c.out;
  EXPECT_EQ(j.fields().at("descriptors").string_value(), "6d");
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
  expectCleanError(run("vision train --image " + kData + "box.png --name x --descriptors 6d --out " + model), "grayscale");
  cv::imwrite(tmp("vision_cli_huge.png"), cv::Mat(10, 9000, CV_8UC3, cv::Scalar(0, 0, 0)));
  expectCleanError(run("vision train --image " + tmp("vision_cli_huge.png") + " --name x --out " + model), "larger than");
  { std::ofstream f(tmp("vision_cli_garbage.pb")); f << "\x08\xff\xff\xff garbage"; }
  expectCleanError(run("vision detect --model " + tmp("vision_cli_garbage.pb") + " --image " + kData + "box.png"), "vision_cli_garbage.pb");
  expectCleanError(run("vision train --image " + kData + "fruits.jpg --name x --descriptors 7q --out " + model), "7q");
  expectCleanError(run("vision watch --model " + tmp("vision_cli_garbage.pb") + " --camera /nonexistent_dir"), "vision_cli_garbage.pb");
  expectCleanError(run("vision learn-object --background " + kData + "fruits.jpg --scene " + kData + "baboon.jpg --out " +
                       tmp("vision_obj.png")), "size");
}

TEST_F(vision_cli, RotationFromLabelledViews) {
  // A turning cylinder: its texture unrolled over 360 columns (1 px per degree) of coloured
  // rectangles; the view at angle a is the 90 columns starting at a (wrapping).
  cv::Mat pano(48, 360, CV_8UC3, cv::Scalar(200, 200, 200));
  uint32_t state = 11;
  auto next = [&state] { state = state * 1664525u + 1013904223u; return state >> 8; };
  for (int i = 0; i < 70; ++i) {
    const cv::Scalar colour(next() % 256, next() % 256, next() % 256);
    const int x = next() % 350, y = next() % 40, w = 4 + next() % 10, h = 3 + next() % 8;
    pano(cv::Rect(x, y, std::min(w, 360 - x), std::min(h, 48 - y))).setTo(colour);
  }
  auto view = [&pano](int a) {
    cv::Mat v(pano.rows, 90, pano.type());
    for (int c = 0; c < 90; ++c) pano.col(((a + c) % 360 + 360) % 360).copyTo(v.col(c));
    return v;
  };
  std::string args;
  for (int a = -180; a < 180; a += 10) {
    const std::string f = tmp("vision_rot_" + std::to_string(a + 180) + ".png");
    cv::imwrite(f, view(a));
    args += " --view " + f + "@" + std::to_string(a);
  }
  const std::string query = tmp("vision_rot_query.png");
  cv::imwrite(query, view(37));
  CliRun r = run("vision rotation" + args + " --image " + query + " --descriptors cch --clusters 16 --dmax 4 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  google::protobuf::Struct s;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(r.out, &s).ok()) << r.out;
  const auto& f = s.fields();
  ASSERT_TRUE(f.count("angle_deg") && f.count("confidence") && f.count("views") && f.count("time_ms"));
  EXPECT_NEAR(f.at("angle_deg").number_value(), 37.0, 6.0);
  EXPECT_EQ(f.at("views").list_value().values_size(), 36);
  // The best-matching training view is a neighbour of the truth (30 or 40 degrees).
  double best = -1, best_angle = 0;
  for (const auto& v : f.at("views").list_value().values()) {
    const auto& vf = v.struct_value().fields();
    if (vf.at("match").number_value() > best) { best = vf.at("match").number_value(); best_angle = vf.at("angle_deg").number_value(); }
  }
  EXPECT_NEAR(best_angle, 35.0, 5.0);
  const std::string one = tmp("vision_rot_180.png");
  expectCleanError(run("vision rotation --view " + one + " --image " + query), "at least two");
  expectCleanError(run("vision rotation --view " + one + " --view " + one + "@x --image " + query), "must be IMG@DEG");
  expectCleanError(run("vision rotation --view " + one + "@0 --view " + one + "@ten --image " + query), "not a number");
  expectCleanError(run("vision rotation --view " + one + "@0 --view /nonexistent.png@10 --image " + query), "/nonexistent.png");
  expectCleanError(run("vision rotation --view " + one + "@0 --view " + one + "@10 --image " + query + " --sigma -1"), "--sigma");
}

}  // namespace
