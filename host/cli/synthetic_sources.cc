#include "host/cli/synthetic_sources.h"

#include <algorithm>
#include <cmath>
#include <random>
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

namespace {

constexpr double kDeg = M_PI / 180.0;

// The open and the closed posture of each finger for the mapping (degrees, sim::fromDegrees
// order: thumb radial, palmar, mcp, ip; index abduction, mcp, pip; little abduction, mcp, pip).
constexpr double kOpenDeg[10] = {30, 10, 0, 0, 0, 0, 0, 0, 0, 0};
constexpr double kClosedDeg[10] = {45, 55, 50, 65, 0, 85, 100, 0, 85, 100};

grasp::GloveFingertips glove(const sim::FingertipPositions& f) { return {f.thumb_m, f.index_m, f.little_m}; }

// The posture with the thumb, index and little closed by c[0], c[1], c[2] in [0, 1].
sim::HandPosture closedBy(const double c[3]) {
  double d[10];
  for (int j = 0; j < 10; ++j) {
    const double share = c[j < 4 ? 0 : j < 7 ? 1 : 2];
    d[j] = kOpenDeg[j] + share * (kClosedDeg[j] - kOpenDeg[j]);
  }
  return sim::fromDegrees(d);
}

}  // namespace

grasp::HumanHandReference mappingHumanReference() {
  const sim::HandGeometry g;
  const double open[3] = {0, 0, 0}, closed[3] = {1, 1, 1};
  const sim::FingertipPositions o = sim::fingertips(g, closedBy(open)), c = sim::fingertips(g, closedBy(closed));
  grasp::HumanHandReference r;
  r[grasp::kGloveThumb] = {g.thumb_base_m, o.thumb_m, c.thumb_m};
  r[grasp::kGloveIndex] = {g.index_base_m, o.index_m, c.index_m};
  r[grasp::kGloveLittle] = {g.little_base_m, o.little_m, c.little_m};
  return r;
}

std::vector<grasp::GraspMapSample> mappingPostures(uint64_t user_seed, bool seven, int random, int grasps) {
  if (random < 0 || grasps < 0) throw Error("posture counts must be >= 0");
  const sim::HumanUser user = sim::HumanUser::fromSeed(user_seed);
  std::mt19937_64 rng(user_seed * 0x2545F4914F6CDD1Dull + 0x6A09E667F3BCC909ull);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<grasp::GraspMapSample> out;
  auto add = [&](sim::HandPosture p, double size_m) {
    p.index.abduction_rad += user.finger_spread_rad;
    p.little.abduction_rad += user.finger_spread_rad;
    out.push_back({glove(sim::fingertips(user.geometry, p)), size_m});
  };
  if (seven) {
    const double none[3] = {0, 0, 0};
    add(closedBy(none), 0);
    for (double share : {1.0, 0.5})
      for (int f = 0; f < 3; ++f) {
        double c[3] = {0, 0, 0};
        c[f] = share;
        add(closedBy(c), 0);
      }
  }
  for (int i = 0; i < random; ++i) {
    const double c[3] = {u(rng), u(rng), u(rng)};
    sim::HandPosture p = closedBy(c);
    // Each joint a few degrees off the finger's mean curl; the fingers' abduction varies too.
    p.thumb.radial_rad += 5 * kDeg * n(rng);
    p.thumb.palmar_rad += 5 * kDeg * n(rng);
    p.thumb.mcp_flexion_rad = std::max(0.0, p.thumb.mcp_flexion_rad + 6 * kDeg * n(rng));
    p.thumb.ip_flexion_rad = std::max(0.0, p.thumb.ip_flexion_rad + 8 * kDeg * n(rng));
    for (sim::FingerPosture* f : {&p.index, &p.little}) {
      f->abduction_rad += 3 * kDeg * n(rng);
      f->mcp_flexion_rad = std::clamp(f->mcp_flexion_rad + 6 * kDeg * n(rng), -10 * kDeg, 95 * kDeg);
      f->pip_flexion_rad = std::clamp(f->pip_flexion_rad + 8 * kDeg * n(rng), 0.0, 110 * kDeg);
    }
    add(p, 0);
  }
  const sim::HumanGraspEmulator emulator(user, sim::GloveNoise{});
  const int types = static_cast<int>(sim::emulatedGraspNames().size());
  for (int i = 0; i < grasps; ++i) {
    const int type = static_cast<int>(u(rng) * types) % types;
    const double size_m = 0.02 + 0.08 * u(rng);
    // finalPosture adds the user's spread already; add() would add it twice.
    sim::HandPosture p = emulator.finalPosture(type, size_m);
    p.index.abduction_rad -= user.finger_spread_rad;
    p.little.abduction_rad -= user.finger_spread_rad;
    add(p, size_m);
  }
  return out;
}

}  // namespace apprentice::cli
