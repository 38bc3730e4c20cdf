// `apprentice grasp recognize --link` end to end: apprentice-firmware (paced, speedup 2) plays
// emulated grasps on its simulated glove (sim endpoint play_glove) with white sensor noise of
// 5 mm per axis on top of the tracker noise the emulated recordings carry, and the CLI, run as
// a process, finds each grasp in the glove stream by still-hand segmentation and recognizes it.
// One trial of every grasp type, taken as they come (not the ones the model gets right): the
// test asserts the rate.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <google/protobuf/struct.pb.h>
#include <gtest/gtest.h>

#include "common/files.h"
#include "host/grasp/grasp_type.h"
#include "host/grasp/hmm_recognizer.h"
#include "host/link/sim_client.h"
#include "host/robot/sim_process.h"
#include "sim/human_hand/glove_recording.h"

namespace apprentice::grasp {
namespace {

namespace fs = std::filesystem;

std::string apprenticeExe() {
  const char* dir = std::getenv("APPRENTICE_BUILD_DIR");
  return std::string(dir ? dir : ".") + "/bin/apprentice";
}

std::string readAll(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return "";
  std::string s;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}

// The hand resting at the grasp's first pose: two identical frames (the glove holds the last).
GloveRecording restAt(const link::GloveSample& f) {
  GloveRecording r;
  r.set_rate_hz(30);
  for (int i = 0; i < 2; ++i) {
    link::GloveSample* g = r.add_frames();
    *g = f;
    g->set_time_us(static_cast<uint64_t>(i) * 33333u);
  }
  return r;
}

void play(link::SimClient& sim, const GloveRecording& r) {
  sim::SimRequest q;
  *q.mutable_play_glove() = r;
  sim.request(q);
}

TEST(GraspLinkTest, RecognizeFindsAndRecognizesGraspsPlayedOnTheSimulatedGlove) {
  char tmpl[] = "/tmp/grasp_link_XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;

  // A single-user model (user 1), as `grasp train` would write it.
  const auto training = sim::synthesizeRecordings(1, graspTypeNames(), 0, 8);
  const HmmGraspRecognizer model = HmmGraspRecognizer::train(training, HmmRecognizerOptions{});
  const std::string model_path = dir + "/model.pb";
  writeProtoFile(model_path, model.toProto());

  robot::SimProcessOptions o;
  o.speedup = 2.0;
  robot::SimProcess proc(o);
  link::SimClient sim(proc.simUrl());
  {
    sim::SimRequest q;
    q.set_glove_noise_m(0.005);  // a noisy glove, beside the recordings' own tracker noise
    sim.request(q);
  }

  int runs = 0, right = 0, right_from_file = 0;
  std::string listing;
  for (const std::string& g : graspTypeNames()) {
    // The user's trial 8 of this type, unseen in training, whatever the model makes of it.
    const GloveRecording grasp = sim::synthesizeRecordings(1, {g}, 8, 1).at(0);
    right_from_file += model.grasps()[static_cast<size_t>(model.classify(grasp))] == g;

    play(sim, restAt(grasp.frames(0)));
    const std::string err = dir + "/" + g + ".err", saved = dir + "/" + g + ".pb";
    const std::string cmd = apprenticeExe() + " grasp recognize --model " + model_path +
                            " --link " + proc.linkUrl() + " --json --timeout-s 60 --save " +
                            saved + " 2> " + err;
    std::FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    // Play the grasp once the CLI has seen the hand at rest (generous wall-time limit).
    const auto t0 = std::chrono::steady_clock::now();
    bool ready = false;
    while (!ready && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
      ready = readAll(err).find("waiting for the grasp") != std::string::npos;
      if (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (ready) play(sim, grasp);
    std::string out;
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int st = pclose(p);
    ASSERT_TRUE(ready) << g << ": the CLI never saw the hand at rest; stderr: " << readAll(err);
    ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << g << ": " << out << readAll(err);

    google::protobuf::Struct s;
    parseJson(out, s, "grasp recognize output");
    const std::string got_grasp = s.fields().at("grasp").string_value();
    right += got_grasp == g;
    listing += g + " -> " + got_grasp + "\n";
    EXPECT_EQ(s.fields().at("method").string_value(), "hmm");
    EXPECT_EQ(s.fields().at("scores").struct_value().fields().size(), 10u);
    EXPECT_FALSE(s.fields().at("robot_grasp").string_value().empty());
    // The segmented grasp is the played one, give or take its ends: the glove's noise holds off
    // the still-hand detection (measured: 1 to 16 frames more than the 28 to 41 played, the
    // most on a loaded machine), so at most 20 frames (0.67 s) more.
    const double frames = s.fields().at("frames").number_value();
    EXPECT_GE(frames, 0.75 * grasp.frames_size()) << g;
    EXPECT_LE(frames, grasp.frames_size() + 20) << g;
    GloveRecording got;
    readProtoFile(saved, got);
    EXPECT_EQ(got.frames_size(), static_cast<int>(frames));
    ++runs;
  }
  std::printf("grasp recognize --link, noisy glove: %d of %d right (from the files: %d)\n%s", right, runs,
              right_from_file, listing.c_str());
  EXPECT_EQ(runs, 10);
  // Single user, the thesis's figure for the HMM is 94 %: over the link with the noisy glove
  // at least 8 of the 10.
  EXPECT_GE(right, 8) << listing;
  {
    sim::SimRequest q;
    *q.mutable_play_glove() = GloveRecording();  // back to the built-in motion
    sim.request(q);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace apprentice::grasp
