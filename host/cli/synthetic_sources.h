// The simulator's synthetic-data generators as the experiments' data sources: emulated users'
// glove recordings (sim/human_hand) for grasp eval and glove synth, and the CODID-like
// benchmark images (sim/camera) for vision bench and make-benchmark. The area libraries take
// these as arguments so that they need no simulator; the command line (and tests) pass these.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "host/grasp/grasp_eval.h"
#include "host/grasp/neural_grasp_map.h"
#include "host/grasp/recognizer.h"
#include "host/vision/vision_bench.h"
#include "proto/grasp_report.pb.h"
#include "sim/camera/codid_benchmark.h"
#include "sim/human_hand/grasp_style.h"

namespace apprentice::cli {

/// Trials first .. first + count - 1 of every listed grasp type by the emulated user of
/// user_seed (a grasp::RecordingSource). Throws apprentice::Error for an unknown grasp.
std::vector<grasp::GloveRecording> emulatedRecordings(uint64_t user_seed, const std::vector<std::string>& grasps,
                                                      int first, int count);

/// The styled emulated users of a style configuration as a grasp::RecordingSource: the user
/// of user_seed performs each type in their own way (sim::HumanUser::fromSeed(seed, styles)).
/// Throws apprentice::Error for an invalid configuration (when called) or an unknown grasp.
grasp::RecordingSource styledRecordingSource(const sim::StyleConfig& styles);

/// The report's account of a style configuration and of the way each of `users` performs
/// every grasp type under it. Throws apprentice::Error for an invalid configuration.
grasp::GraspEvalStyledUsers styledUsersReport(const sim::StyleConfig& styles, const std::vector<uint64_t>& users);

/// The CODID-like benchmark of a seed, textures from texture_dir. Throws apprentice::Error
/// naming a missing texture.
sim::camera::CodidBenchmark codidBenchmark(uint64_t seed, int arrangements, const std::string& texture_dir);

/// A benchmark as vision bench takes it.
vision::DetectionBenchmark detectionBenchmark(const sim::camera::CodidBenchmark& benchmark);

/// codidBenchmark as a vision::BenchmarkSource.
vision::BenchmarkSource codidSource(const std::string& texture_dir);

/// The grasp recognizer the robot brings to a demonstration (teach record, teach eval): the
/// model file at model_path, or, when empty, an HMM recognizer (4.3.4) trained now on emulated
/// users 901-903 (10 trials of every grasp type each), people other than the demonstrating
/// person. Throws apprentice::Error for a bad model file.
std::unique_ptr<grasp::GraspRecognizer> teachingGraspRecognizer(const std::string& model_path);

/// The human side of the grasp mapping's finger correspondence (4.1.2): each glove finger's
/// base and its fingertip sensor open and closed, on sim/human_hand's nominal hand.
grasp::HumanHandReference mappingHumanReference();

/// Hand postures of the emulated user of user_seed for the grasp mapping network, as the glove
/// sees them (noise-free fingertip sensors, eq. 4.1): when `seven`, the thesis's seven training
/// postures (4.1.3: open hand, each finger closed, each finger half closed); then `random`
/// postures with each finger closed by its own random amount (so several fingers are often
/// closed at once), each joint a few degrees off the finger's mean curl; then `grasps` final
/// postures of the emulator's ten grasp types on random object sizes (4.1.4). All randomness
/// comes from user_seed.
std::vector<grasp::GraspMapSample> mappingPostures(uint64_t user_seed, bool seven, int random, int grasps);

/// Where OpenCV's sample photographs are on Debian (opencv-doc), the textures' default.
inline constexpr const char* kCodidTextures = "/usr/share/doc/opencv-doc/examples/data";

}  // namespace apprentice::cli
