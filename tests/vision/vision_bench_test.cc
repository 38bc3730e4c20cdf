// vision bench as a library function (host/vision/vision_bench.h) on one generated arrangement
// (sim/camera, the generator the command line passes).
#include "host/vision/vision_bench.h"

#include <gtest/gtest.h>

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
}

}  // namespace
}  // namespace apprentice::vision
