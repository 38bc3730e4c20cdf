// A recorded demonstration on apprentice-firmware with ground truth refused: the simulated
// person moves two printed objects; the robot, from the glove stream and the scene camera
// alone, finds both handlings, the objects that moved and where they now stand (within 1 cm
// and 5 degrees of the person's script), and writes the recording whole. A script the person
// cannot perform is refused with the reason before anything moves.
#include "host/teaching/demonstration_recording.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/files.h"
#include "host/cli/synthetic_sources.h"
#include "host/grasp/hmm_recognizer.h"
#include "host/robot/camera_setup.h"
#include "host/robot/object_teaching.h"
#include "host/task_robot/vision_run.h"
#include "host/task/geometry.h"
#include "host/teaching/teaching_script.h"
#include "sim/human_hand/human_hand.h"
#include "tests/common/expect_error.h"

namespace apprentice::teaching {
namespace {

namespace fs = std::filesystem;

// A small recognizer: an HMM per grasp type from two emulated users' five trials each.
grasp::HmmGraspRecognizer recognizer() {
  std::vector<grasp::GloveRecording> training;
  for (uint64_t user : {901, 902})
    for (auto& r : cli::emulatedRecordings(user, sim::emulatedGraspNames(), 0, 5)) training.push_back(std::move(r));
  grasp::HmmRecognizerOptions o;
  o.emission_smoothing_m = 0.015;
  return grasp::HmmGraspRecognizer::train(training, o);
}

TEST(DemonstrationRecording, TheRobotSeesWhatThePersonMovedAndWhereFromGloveAndCameraAlone) {
  const TeachingScript script = loadScript(std::string(APPRENTICE_SOURCE_DIR) + "/examples/teaching/script.json");
  task_robot::SimulatedRobot r(task_robot::simulatorOptions(task_robot::Perception::kVision, 1.0));
  const sim::Scene scene = robot::withArmOutOfView(script.scene);
  r.sim.loadScene(scene);
  const vision::CalibratedCamera cal = robot::calibrateOnClearedTable(r.sim, scene);
  const robot::TaughtObjects taught = robot::teachSceneObjects(r.sim, scene, cal);
  ASSERT_EQ(taught.learned.size(), 2u);
  r.sim.loadScene(scene);
  const grasp::HmmGraspRecognizer hmm = recognizer();

  // A target out of the person's reach, and one on another object: refused, nothing moves.
  std::vector<sim::DemonstrationMove> bad = script.moves;
  bad[0].set_x(-3.0);
  test::expectErrorIn([&] { checkDemonstration(r.sim, bad, {}); }, {"cannot perform", "move 1", "off the table"});
  bad = script.moves;
  bad[0].set_x(-0.60);
  bad[0].set_y(0.05);  // where the block stands
  test::expectErrorIn([&] { checkDemonstration(r.sim, bad, {}); }, {"cannot perform"});

  RecordOptions opt;
  opt.seed = 3;
  const RecordedDemonstration rec = recordDemonstration(r.link, r.sim, cal, taught.learned, hmm, script.moves, opt);
  // The whole run refused ground truth.
  EXPECT_THROW(r.sim.getPoses(), Error);

  ASSERT_EQ(rec.handlings.size(), script.moves.size());
  const task::Demonstration obs = observations(rec);
  ASSERT_EQ(obs.moves_size(), int(script.moves.size()));
  for (int k = 0; k < obs.moves_size(); ++k) {
    SCOPED_TRACE(k);
    const sim::DemonstrationMove& s = script.moves[size_t(k)];
    EXPECT_EQ(obs.moves(k).object(), s.object());
    EXPECT_LT(std::hypot(obs.moves(k).x() - s.x(), obs.moves(k).y() - s.y()), 0.01);
    EXPECT_LT(std::abs(task::wrapAngle_deg(obs.moves(k).theta_deg() - s.theta_deg())), 5.0);
    EXPECT_FALSE(obs.moves(k).grasp().empty());
    EXPECT_GT(rec.handlings[size_t(k)].moved_m, 0.2);
  }
  // The initial poses: where the scene put the objects.
  ASSERT_EQ(obs.initial_size(), 2);
  for (const auto& m : obs.initial()) {
    const auto& o = m.object() == "box" ? scene.objects(0) : scene.objects(1);
    EXPECT_LT(std::hypot(m.x() - o.pose().position_m().x(), m.y() - o.pose().position_m().y()), 0.005);
  }
  // The handlings agree with the person's own account (served for tests only).
  sim::SimRequest status;
  status.set_get_demonstration(true);
  const sim::DemonstrationStatus truth = r.sim.request(status).demonstration();
  ASSERT_EQ(truth.completed_size(), 2);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(double(rec.handlings[size_t(k)].handling.close_us) * 1e-6, double(truth.completed(k).grasp_closed_us()) * 1e-6, 0.5);
    EXPECT_NEAR(double(rec.handlings[size_t(k)].handling.open_us) * 1e-6, double(truth.completed(k).released_us()) * 1e-6, 0.5);
    std::printf("move %d: grasp %s, recognized %s\n", k, truth.completed(k).grasp().c_str(),
                rec.handlings[size_t(k)].grasp.c_str());
  }

  // Written whole; an existing folder is refused and left as it was.
  const fs::path dir = fs::temp_directory_path() / ("recording_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  writeRecording(dir.string(), rec);
  task::DemonstrationSet back;
  readJsonFile((dir / "observations.json").string(), back);
  ASSERT_EQ(back.demonstrations_size(), 1);
  EXPECT_EQ(back.demonstrations(0).moves_size(), 2);
  EXPECT_TRUE(fs::exists(dir / "glove.pb"));
  EXPECT_TRUE(fs::exists(dir / "recording.json"));
  EXPECT_TRUE(fs::exists(dir / "frames" / "0000.png"));
  test::expectErrorIn([&] { writeRecording(dir.string(), rec); }, {"exists"});
  fs::remove_all(dir);
  // A folder that cannot be made leaves nothing behind.
  EXPECT_THROW(writeRecording("/proc/no/such/recording", rec), std::exception);
  EXPECT_FALSE(fs::exists("/proc/no/such/recording"));
}

}  // namespace
}  // namespace apprentice::teaching
