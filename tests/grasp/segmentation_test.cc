// Still-hand segmentation of a continuous glove stream (host/grasp/segmentation.h): a stream
// of motion, rest, an emulated grasp and rest again gives back the grasp.
#include "host/grasp/segmentation.h"

#include <random>

#include <gtest/gtest.h>

#include "common/error.h"
#include "sim/human_hand/glove_recording.h"

namespace apprentice::grasp {
namespace {

using Phase = StillHandSegmenter::Phase;

// Appends frames to a stream, re-stamping them at 30 Hz after the stream's last frame.
struct Stream {
  std::vector<link::GloveSample> frames;
  std::mt19937_64 rng{5};
  void add(link::GloveSample f, double noise_m = 0) {
    f.set_time_us(frames.empty() ? 0 : frames.back().time_us() + 33333);
    std::normal_distribution<double> n(0, noise_m > 0 ? noise_m : 1);
    if (noise_m > 0)
      for (auto& s : *f.mutable_sensors()) {
        s.set_x_m(s.x_m() + noise_m * n(rng));
        s.set_y_m(s.y_m() + noise_m * n(rng));
        s.set_z_m(s.z_m() + noise_m * n(rng));
      }
    frames.push_back(f);
  }
  void hold(const link::GloveSample& f, int n, double noise_m = 0) {
    for (int i = 0; i < n; ++i) add(f, noise_m);
  }
  void play(const GloveRecording& r) {
    for (const auto& f : r.frames()) add(f);
  }
};

GloveRecording trial(const std::string& grasp, int n) {
  return sim::synthesizeRecordings(3, {grasp}, n, 1).at(0);
}

TEST(StillHandSegmenterTest, FindsTheGraspBetweenTwoRests) {
  for (const std::string g : {"large_diameter", "precision_disc", "platform"}) {
    const GloveRecording other = trial("small_diameter", 0), grasp = trial(g, 1);
    Stream s;
    s.play(other);  // the hand moving: no rest yet
    s.hold(grasp.frames(0), 20, 0.001);
    const size_t first = s.frames.size();
    s.play(grasp);
    const size_t last = s.frames.size() - 1;
    s.hold(grasp.frames(grasp.frames_size() - 1), 20, 0.001);

    StillHandSegmenter seg;
    std::vector<Phase> seen;
    for (const auto& f : s.frames) {
      const Phase p = seg.add(f);
      if (seen.empty() || seen.back() != p) seen.push_back(p);
    }
    ASSERT_EQ(seen, (std::vector<Phase>{Phase::kWaitingForRest, Phase::kAtRest, Phase::kGrasping,
                                        Phase::kDone}))
        << g;
    const GloveRecording got = seg.grasp();
    const auto at = [&](size_t i) { return s.frames[i].time_us(); };
    // The slow start of the reach and the last of the closure are kept, within 3 frames.
    EXPECT_LE(got.frames(0).time_us(), at(first + 3)) << g;
    EXPECT_GE(got.frames(0).time_us(), at(first - 3)) << g;
    EXPECT_GE(got.frames(got.frames_size() - 1).time_us(), at(last - 3)) << g;
    EXPECT_LE(got.frames(got.frames_size() - 1).time_us(), at(last + 3)) << g;
    EXPECT_DOUBLE_EQ(got.rate_hz(), 30.0);
  }
}

TEST(StillHandSegmenterTest, AHandThatNeverRestsIsNoGrasp) {
  Stream s;
  for (int n = 0; n < 4; ++n) s.play(trial("medium_wrap", n));
  StillHandSegmenter seg;
  for (const auto& f : s.frames) EXPECT_EQ(seg.add(f), Phase::kWaitingForRest);
  EXPECT_THROW(seg.grasp(), Error);
}

TEST(StillHandSegmenterTest, AGraspThatNeverEndsIsAnError) {
  const GloveRecording g = trial("light_tool", 0);
  Stream s;
  s.hold(g.frames(0), 12);
  for (int n = 0; n < 12; ++n) s.play(trial("medium_wrap", n));  // about 12 s of motion
  StillHandSegmenter seg(StillHandOptions{0.3, 0.02, 5.0});
  try {
    for (const auto& f : s.frames) seg.add(f);
    FAIL() << "a 12 s grasp was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did not come to rest"), std::string::npos) << e.what();
  }
}

TEST(StillHandSegmenterTest, BadOptionsAndFramesAreRejected) {
  EXPECT_THROW(StillHandSegmenter(StillHandOptions{0, 0.02, 10}), Error);
  EXPECT_THROW(StillHandSegmenter(StillHandOptions{0.3, -1, 10}), Error);
  EXPECT_THROW(StillHandSegmenter(StillHandOptions{0.3, 0.02, 0.2}), Error);
  EXPECT_THROW(StillHandSegmenter(StillHandOptions{}, 0), Error);
  StillHandSegmenter seg;
  link::GloveSample f = trial("platform", 0).frames(0);
  f.mutable_sensors()->RemoveLast();
  EXPECT_THROW(seg.add(f), Error);
}

}  // namespace
}  // namespace apprentice::grasp
