// The reports as the command line prints them: the JSON keys of the experiments that run in
// seconds (grasp eval, vision bench, bench planner) against the lists of tests/cli/report_keys/
// (the slow ones, over the link, are checked by their areas' tests with the same printer), the
// printing rules of proto/report.proto, and no 64-bit integer in any report.
#include <gtest/gtest.h>

#include <string>

#include <google/protobuf/descriptor.h>

#include "host/cli/report_output.h"
#include "proto/fixture_report.pb.h"
#include "proto/grasp_map.pb.h"
#include "proto/grasp_report.pb.h"
#include "proto/map_report.pb.h"
#include "proto/robot_report.pb.h"
#include "proto/task_report.pb.h"
#include "proto/task_robot_report.pb.h"
#include "proto/teleop_report.pb.h"
#include "proto/vision_report.pb.h"
#include "tests/cli/report_keys.h"
#include "tests/cli/run_cli.h"

namespace {

using apprentice::test::expectedKeyPaths;
using apprentice::test::keyPaths;
using apprentice::test::missingFrom;

void expectKeys(const std::string& args, const std::string& name) {
  const auto r = apprentice::test::runCli(args + " --json");
  ASSERT_EQ(r.status, 0) << args;
  bool ok = false;
  const auto got = keyPaths(r.out, &ok);
  ASSERT_TRUE(ok) << args << ": not JSON:\n" << r.out;
  const auto want = expectedKeyPaths(name);
  ASSERT_FALSE(want.empty()) << "no key list " << name;
  EXPECT_EQ(got, want) << args << "\nkeys not printed any more:\n"
                       << missingFrom(want, got) << "keys not printed before:\n" << missingFrom(got, want);
}

TEST(CliReportKeys, GraspEval) {
  expectKeys("grasp eval --seed 1 --single-per-grasp 4 --multi-train 2 --multi-test 1 --clusters 8 "
             "--restarts 1 --iterations 5 --intention-codebooks 1",
             "grasp_eval");
}

TEST(CliReportKeys, VisionBench) {
  expectKeys("vision bench --seed 1 --arrangements 1 --methods 6d,sift --speed-reps 1", "vision_bench");
}

TEST(CliReportKeys, BenchPlanner) {
  expectKeys("bench planner --repetitions 1 --baseline-max-states 1000", "bench_planner");
}

TEST(CliReportOutput, UnsetWrappersPrintNullAndInlineGroupsJoinTheirObject) {
  apprentice::fixture::FixtureEvalSeed seed;
  seed.set_seed(3);
  auto* ok = seed.add_runs();
  ok->set_experiment("obstacle");
  ok->mutable_figures()->set_rms_deviation_m(0.25);
  ok->mutable_figures()->mutable_detour_figures()->mutable_detour()->mutable_k_drop_s()->set_value(0.5);
  auto* failed = seed.add_runs();
  failed->set_experiment("following");
  failed->mutable_error()->set_value("lost the link");
  google::protobuf::Value doc;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(apprentice::cli::reportJson(seed), &doc).ok());
  const auto& f = doc.struct_value().fields();
  EXPECT_EQ(f.at("seed").number_value(), 3);
  EXPECT_TRUE(f.at("error").has_null_value());  // unset StringValue
  EXPECT_EQ(f.at("states").number_value(), 0);  // zeros print
  const auto& a = f.at("runs").list_value().values(0).struct_value().fields();
  EXPECT_EQ(a.at("rms_deviation_m").number_value(), 0.25);  // the figures' keys are the run's
  EXPECT_FALSE(a.count("figures"));
  EXPECT_FALSE(a.count("detour_figures"));
  const auto& detour = a.at("detour").struct_value().fields();
  EXPECT_EQ(detour.at("k_drop_s").number_value(), 0.5);
  EXPECT_TRUE(detour.at("regained").has_null_value());
  EXPECT_TRUE(detour.at("return_segment").has_null_value());
  EXPECT_FALSE(a.count("state_agreement"));  // an unset group prints nothing
  EXPECT_TRUE(a.at("error").has_null_value());
  EXPECT_FALSE(a.at("fixture").bool_value());
  const auto& b = f.at("runs").list_value().values(1).struct_value().fields();
  EXPECT_EQ(b.at("error").string_value(), "lost the link");
  EXPECT_FALSE(b.count("rms_deviation_m"));  // a failed run has no figures
  EXPECT_EQ(b.size(), 4u) << apprentice::cli::reportJson(seed);
}

TEST(CliReportOutput, CountsPrintAsNumbers) {
  apprentice::task::PlannerBenchReport r;
  r.set_baseline_max_states(4000000000u);
  google::protobuf::Value doc;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(apprentice::cli::reportJson(r), &doc).ok());
  EXPECT_EQ(doc.struct_value().fields().at("baseline_max_states").number_value(), 4e9);
}

// The JSON mapping prints 64-bit integers as strings: no report may hold one.
TEST(CliReportOutput, NoReportHasA64BitInteger) {
  using google::protobuf::FieldDescriptor;
  const google::protobuf::FileDescriptor* files[] = {
      apprentice::fixture::FixtureEvalReport::descriptor()->file(),
      apprentice::grasp::GraspEvalReport::descriptor()->file(),
      apprentice::grasp::GraspMapEvalReport::descriptor()->file(),
      apprentice::map::MapFollowReport::descriptor()->file(),
      apprentice::robot::StatusReport::descriptor()->file(),
      apprentice::task::PlannerBenchReport::descriptor()->file(),
      apprentice::task_robot::ImitationReport::descriptor()->file(),
      apprentice::teleop::TeleopReport::descriptor()->file(),
      apprentice::vision::VisionBenchReport::descriptor()->file()};
  int fields = 0;
  for (const auto* file : files) {
    for (int m = 0; m < file->message_type_count(); ++m) {
      const auto* d = file->message_type(m);
      for (int i = 0; i < d->field_count(); ++i, ++fields) {
        const auto t = d->field(i)->cpp_type();
        EXPECT_TRUE(t != FieldDescriptor::CPPTYPE_INT64 && t != FieldDescriptor::CPPTYPE_UINT64)
            << d->full_name() << "." << d->field(i)->name();
      }
    }
  }
  EXPECT_GT(fields, 100);
}

}  // namespace
