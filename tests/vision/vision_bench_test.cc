// vision bench as a library function (host/vision/vision_bench.h) on one generated arrangement
// (sim/camera, the generator the command line passes).
#include "host/vision/vision_bench.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "host/cli/synthetic_sources.h"
#include "tests/common/expect_error.h"

namespace apprentice::vision {
namespace {

const BenchmarkSource codid = cli::codidSource(cli::kCodidTextures);

VisionBenchOptions small() {
  VisionBenchOptions o;
  o.arrangements = 1;
  o.methods = {"6d", "color-histogram"};
  o.speed_repetitions = 1;
  return o;
}

TEST(vision_Bench, OneArrangementGivesRatesAndSpeedsAndIsRepeatable) {
  const VisionBenchReport r = runVisionBenchmark(small(), codid);
  EXPECT_EQ(r.seed(), 1u);
  EXPECT_EQ(r.images(), 2u);  // one arrangement under two lightings
  EXPECT_EQ(r.width(), 320u);
  EXPECT_EQ(r.height(), 200u);
  EXPECT_EQ(r.window_px(), 30u);
  ASSERT_EQ(r.rows_size(), 2);
  EXPECT_EQ(r.rows(0).method(), "6d");
  EXPECT_EQ(r.rows(1).method(), "color-histogram");
  for (const auto& row : r.rows()) {
    for (double rate : {row.same_lighting(), row.changed_lighting()}) {
      EXPECT_GE(rate, 0.0) << row.method();
      EXPECT_LE(rate, 1.0) << row.method();
    }
    EXPECT_GT(row.ms_per_image(), 0.0);
    EXPECT_NEAR(row.ms_per_image(), 10 * row.ms_per_search(), 1e-9 * row.ms_per_image());  // ten objects
  }
  EXPECT_GT(r.rows(0).same_lighting(), 0.5);  // 6d finds most of the objects it was trained on
  ASSERT_EQ(r.speed_size(), 2);
  for (const auto& s : r.speed()) {
    EXPECT_EQ(s.repetitions(), 1u);
    EXPECT_GT(s.rfch_ms(), 0.0);
    EXPECT_FALSE(s.simd().empty());
  }
  // Detection is deterministic; only the times differ from run to run.
  const VisionBenchReport again = runVisionBenchmark(small(), codid);
  ASSERT_EQ(again.rows_size(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(again.rows(i).same_lighting(), r.rows(i).same_lighting());
    EXPECT_EQ(again.rows(i).changed_lighting(), r.rows(i).changed_lighting());
  }
}

TEST(vision_Bench, AFrameIsSearchedForAllObjectsAgainstMatchTemplate) {
  VisionBenchOptions o = small();
  EXPECT_FALSE(runVisionBenchmark(o, codid).has_frame());  // only when asked
  o.frame_size = "640x480";
  const VisionBenchReport r = runVisionBenchmark(o, codid);
  ASSERT_TRUE(r.has_frame());
  const FrameSpeedReport& f = r.frame();
  EXPECT_EQ(f.width(), 640u);
  EXPECT_EQ(f.height(), 480u);
  EXPECT_EQ(f.objects(), 10u);
  EXPECT_GT(f.ms_per_frame(), 0.0);
  EXPECT_GT(f.baseline_ms(), 0.0);
  EXPECT_NEAR(f.ratio_to_baseline(), f.ms_per_frame() / f.baseline_ms(), 1e-12);
  EXPECT_GE(f.threads(), 1u);
  // The frame is the first four test images, 2 x 2, at the asked size.
  const DetectionBenchmark b = codid(1, 2);
  const cv::Mat frame = benchmarkFrame(b, {640, 480});
  EXPECT_EQ(frame.size(), cv::Size(640, 480));
  cv::Mat top_left;
  cv::resize(b.scenes[0].bgr, top_left, {320, 240}, 0, 0, cv::INTER_AREA);
  EXPECT_LT(cv::norm(frame(cv::Rect(0, 0, 320, 240)), top_left, cv::NORM_L1) / (320.0 * 240 * 3), 8.0);
}

TEST(vision_Bench, FrameSizesAreParsedAndBadOnesNamed) {
  EXPECT_EQ(parseFrameSize("640x480"), cv::Size(640, 480));
  EXPECT_EQ(parseFrameSize("64x4096"), cv::Size(64, 4096));
  for (const char* bad : {"640", "640x", "x480", "640x480x3", "640*480", "32x480", "640x5000", "-640x480", "640x480 "})
    test::expectErrorNaming([&] { parseFrameSize(bad); }, "--frame-size");
}

TEST(vision_Bench, BadOptionsAreRefusedBeforeTheBenchmarkIsMade) {
  const BenchmarkSource never = [](uint64_t, int) -> DetectionBenchmark {
    ADD_FAILURE() << "the benchmark was made";
    return {};
  };
  using test::expectErrorNaming;
  VisionBenchOptions o = small();
  o.arrangements = 0;
  expectErrorNaming([&] { runVisionBenchmark(o, never); }, "--arrangements");
  o = small();
  o.window_px = 31;
  expectErrorNaming([&] { runVisionBenchmark(o, never); }, "--window");
  o.window_px = 30;
  o.speed_repetitions = 0;
  expectErrorNaming([&] { runVisionBenchmark(o, never); }, "--speed-reps");
  o.speed_repetitions = 1;
  o.simd = "mmx";
  expectErrorNaming([&] { runVisionBenchmark(o, never); }, "--simd");
  o.simd = "auto";
  o.methods = {"6d", "nothing"};
  expectErrorNaming([&] { runVisionBenchmark(o, never); }, "nothing");
  o.methods = {};
  o.frame_size = "640by480";
  expectErrorNaming([&] { runVisionBenchmark(o, never); }, "--frame-size");
}

}  // namespace
}  // namespace apprentice::vision
