#include "host/cli/synthetic_sources.h"

#include <stdexcept>

#include "common/error.h"
#include "common/files.h"
#include "host/grasp/hmm_recognizer.h"
#include "sim/human_hand/human_hand.h"
#include "sim/human_hand/glove_recording.h"

namespace apprentice::cli {

std::vector<grasp::GloveRecording> emulatedRecordings(uint64_t user_seed, const std::vector<std::string>& grasps,
                                                      int first, int count) {
  try {
    return sim::synthesizeRecordings(user_seed, grasps, first, count);
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
}

grasp::RecordingSource styledRecordingSource(const sim::StyleConfig& styles) {
  return [styles](uint64_t user_seed, const std::vector<std::string>& grasps, int first, int count) {
    try {
      return sim::synthesizeStyledRecordings(user_seed, styles, grasps, first, count);
    } catch (const std::invalid_argument& e) {
      throw Error(e.what());
    }
  };
}

grasp::GraspEvalStyledUsers styledUsersReport(const sim::StyleConfig& styles, const std::vector<uint64_t>& users) {
  grasp::GraspEvalStyledUsers r;
  try {
    styles.validate();
    r.set_style_seed(static_cast<uint32_t>(styles.style_seed));
    r.set_ways_per_grasp(static_cast<uint32_t>(styles.ways_per_grasp));
    r.set_time_jitter_s(styles.time_jitter_s);
    r.set_drop_probability(styles.drop_probability);
    r.set_sensor_noise_min(styles.sensor_noise_min);
    r.set_sensor_noise_max(styles.sensor_noise_max);
    const auto& names = sim::emulatedGraspNames();
    for (uint64_t u : users) {
      const sim::HumanUser h = sim::HumanUser::fromSeed(u, styles);
      for (size_t g = 0; g < names.size(); ++g)
        r.add_ways(h.name() + " " + names[g] + ": " + h.grasp_styles[g].describe());
    }
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
  return r;
}

sim::camera::CodidBenchmark codidBenchmark(uint64_t seed, int arrangements, const std::string& texture_dir) {
  sim::camera::CodidOptions o;
  o.seed = seed;
  o.arrangements = arrangements;
  o.texture_dir = texture_dir;
  try {
    return sim::camera::generateCodid(o);
  } catch (const std::runtime_error& e) {
    throw Error(e.what());
  }
}

vision::DetectionBenchmark detectionBenchmark(const sim::camera::CodidBenchmark& b) {
  vision::DetectionBenchmark d;
  for (const auto& t : b.training) d.objects.push_back({t.name, t.bgr, t.mask});
  for (const auto& t : b.tests) {
    vision::BenchScene s;
    s.lighting = t.lighting;
    s.bgr = t.bgr;
    for (const auto& lb : t.targets) s.boxes.push_back(lb.box);
    d.scenes.push_back(s);
  }
  d.width_px = b.camera.width;
  d.height_px = b.camera.height;
  return d;
}

vision::BenchmarkSource codidSource(const std::string& texture_dir) {
  return [texture_dir](uint64_t seed, int arrangements) {
    return detectionBenchmark(codidBenchmark(seed, arrangements, texture_dir));
  };
}

std::unique_ptr<grasp::GraspRecognizer> teachingGraspRecognizer(const std::string& model_path) {
  if (!model_path.empty()) {
    grasp::GraspRecognizerModel model;
    readProtoFile(model_path, model);
    return grasp::recognizerFromProto(model, model_path);
  }
  std::vector<grasp::GloveRecording> training;
  for (uint64_t user : {901, 902, 903})
    for (auto& r : emulatedRecordings(user, sim::emulatedGraspNames(), 0, 10)) training.push_back(std::move(r));
  return std::make_unique<grasp::HmmGraspRecognizer>(grasp::HmmGraspRecognizer::train(training, {}));
}

}  // namespace apprentice::cli
