// `apprentice glove synth`, `apprentice grasp train|recognize|eval`: grasp recognition from
// the data glove (thesis 4.3) on recordings from the human hand emulator or a real glove.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>

#include <CLI/CLI.hpp>

#include "host/cli/registry.h"
#include "common/error.h"
#include "common/files.h"
#include "host/common/json_out.h"
#include "host/grasp/evaluation.h"
#include "host/grasp/grasp_mapping.h"
#include "host/grasp/grasp_type.h"
#include "host/grasp/plot.h"
#include "host/grasp/recording.h"
#include "host/grasp/segmentation.h"
#include "host/link/glove_stream.h"
#include "host/link/link_client.h"
#include "sim/human_hand/glove_recording.h"

namespace apprentice::cli {
namespace {

namespace fs = std::filesystem;
using namespace apprentice::grasp;

std::string pct(double r) {
  char b[16];
  std::snprintf(b, sizeof b, "%5.1f%%", 100.0 * r);
  return b;
}

void makeDirs(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create directory: " + ec.message());
}

std::vector<GloveRecording> synth(uint64_t user, const std::vector<std::string>& grasps,
                                  int first, int count) {
  try {
    return sim::synthesizeRecordings(user, grasps, first, count);
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
}

// ---- glove synth ---------------------------------------------------------------------------
struct SynthArgs {
  int users = 1, per_grasp = 20;
  uint64_t seed = 1;
  std::string grasps = "all", out;
  bool json = false;
};

void runSynth(const SynthArgs& a) {
  if (a.users < 1) throw Error("--users must be >= 1, got " + std::to_string(a.users));
  if (a.per_grasp < 1) throw Error("--per-grasp must be >= 1, got " + std::to_string(a.per_grasp));
  const std::vector<std::string> grasps = parseGraspList(a.grasps);
  int written = 0;
  json::Object users_json;
  std::vector<json::Value> user_names;
  for (int u = 0; u < a.users; ++u) {
    const uint64_t seed = a.seed + static_cast<uint64_t>(u);
    const auto recs = synth(seed, grasps, 0, a.per_grasp);
    for (size_t i = 0; i < recs.size(); ++i) {
      const int n = static_cast<int>(i % static_cast<size_t>(a.per_grasp));
      const std::string dir = a.out + "/" + recs[i].grasp();
      makeDirs(dir);
      writeProtoFile(dir + "/" + recs[i].user() + "_" + std::to_string(n) + ".pb", recs[i]);
      ++written;
    }
    user_names.push_back(json::string(sim::HumanUser::fromSeed(seed).name()));
  }
  json::Object o;
  json::set(o, "out", json::string(a.out));
  json::set(o, "recordings", json::number(written));
  json::set(o, "users", json::array(user_names));
  std::ostringstream text;
  text << "wrote " << written << " recordings (" << a.users << " user(s) x " << grasps.size()
       << " grasp types x " << a.per_grasp << ") to " << a.out;
  emit(a.json, json::print(o), text.str());
}

// ---- grasp train ---------------------------------------------------------------------------
struct TrainArgs {
  std::string dir, method = "hmm", out;
  double fraction = 1.0;
  uint64_t seed = 1;
  int clusters = 50, states = 5;
  double emission_smoothing_m = -1;
  bool json = false;
};

MethodOptions methodOptions(uint64_t seed, int clusters, int states, double smoothing_m) {
  if (!std::isfinite(smoothing_m))
    throw Error("--emission-smoothing-m must be a number (< 0: chosen by cross-validation)");
  MethodOptions o;
  o.hmm.seed = seed;
  o.hmm.clusters = clusters;
  o.hmm.states = states;
  o.hmm.emission_smoothing_m = smoothing_m < 0 ? -1.0 : smoothing_m;
  o.trajectory.seed = seed;
  return o;
}

void runTrain(const TrainArgs& a) {
  if (!(a.fraction > 0 && a.fraction <= 1))
    throw Error("--fraction must be in (0, 1], got " + std::to_string(a.fraction));
  if (a.clusters < 2) throw Error("--clusters must be >= 2");
  if (a.states < 1) throw Error("--states must be >= 1");
  std::vector<GloveRecording> recs = readRecordingFolder(a.dir);
  if (a.fraction < 1)
    for (auto& r : recs) r = firstFraction(r, a.fraction);
  const auto t0 = std::chrono::steady_clock::now();
  const auto rec = trainRecognizer(a.method, recs,
                                   methodOptions(a.seed, a.clusters, a.states, a.emission_smoothing_m));
  const double train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  GraspRecognizerModel model = rec->toProto();
  model.set_fraction(a.fraction);
  writeProtoFile(a.out, model);
  json::Object o;
  json::set(o, "method", json::string(a.method));
  json::set(o, "recordings", json::number(static_cast<double>(recs.size())));
  std::vector<json::Value> g;
  for (const auto& s : rec->grasps()) g.push_back(json::string(s));
  json::set(o, "grasps", json::array(g));
  json::set(o, "train_s", json::number(train_s));
  json::set(o, "out", json::string(a.out));
  std::ostringstream text;
  text << "trained " << a.method << " on " << recs.size() << " recordings of "
       << rec->grasps().size() << " grasp types in " << train_s << " s -> " << a.out;
  if (const auto* h = dynamic_cast<const HmmGraspRecognizer*>(rec.get())) {
    json::set(o, "emission_smoothing_m", json::number(h->emissionSmoothing()));
    text << " (emission smoothing h = " << h->emissionSmoothing() << " m)";
  }
  emit(a.json, json::print(o), text.str());
}

// ---- grasp recognize -----------------------------------------------------------------------
struct RecognizeArgs {
  std::string model, input, link, mapping, save;
  double fraction = 1.0;
  int frames = 0;  // 0: still-hand segmentation
  StillHandOptions still;
  double timeout_s = 30.0;
  bool json = false;
};

// Records a grasp from a running firmware's glove stream (30 Hz). With --frames N the grasp
// is the next N samples. Otherwise the still-hand segmenter finds it: the hand rests, moves,
// and rests again (host/grasp/segmentation.h); progress goes to stderr.
GloveRecording recordFromLink(const RecognizeArgs& a) {
  if (a.frames != 0 && a.frames < kMinRecordingFrames)
    throw Error("--frames must be >= " + std::to_string(kMinRecordingFrames) +
                " (or 0 for still-hand segmentation)");
  if (!(a.timeout_s > 0)) throw Error("--timeout-s must be > 0");
  const bool segment = a.frames == 0;
  StillHandSegmenter segmenter(a.still, 30.0);  // validates the still-hand options
  StillHandSegmenter::Phase shown = segmenter.phase();
  std::string failure;
  link::LinkClient client;
  client.open(a.link);
  GloveRecording rec;
  rec.set_rate_hz(30.0);
  rec.set_user("link:" + a.link);
  std::mutex mu;
  std::condition_variable cv;
  bool complete = false;
  if (segment) {
    std::fprintf(stderr, "grasp recognize: %s\n", phaseName(shown));
    std::fflush(stderr);
  }
  {
    link::GloveStream glove(client, 10, [&](const link::GloveSample& sample) {
      std::lock_guard<std::mutex> lock(mu);
      if (complete || !failure.empty()) return;
      if (!segment) {
        *rec.add_frames() = sample;
        complete = rec.frames_size() >= a.frames;
      } else {
        try {
          const StillHandSegmenter::Phase p = segmenter.add(sample);
          if (p != shown) {
            shown = p;
            std::fprintf(stderr, "grasp recognize: %s\n", phaseName(p));
            std::fflush(stderr);
          }
          complete = p == StillHandSegmenter::Phase::kDone;
        } catch (const Error& err) {
          failure = err.what();
        }
      }
      if (complete || !failure.empty()) cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mu);
    cv.wait_for(lock, std::chrono::duration<double>(a.timeout_s),
                [&] { return complete || !failure.empty(); });
  }
  client.close();
  std::lock_guard<std::mutex> lock(mu);  // the reader thread is gone; for the analyser
  if (!failure.empty()) throw Error(a.link + " glove stream: " + failure);
  if (!complete) {
    if (!segment)
      throw Error(a.link + ": only " + std::to_string(rec.frames_size()) + " of " +
                  std::to_string(a.frames) + " glove samples arrived within " +
                  std::to_string(a.timeout_s) + " s");
    throw Error(a.link + ": no complete grasp within " + std::to_string(a.timeout_s) +
                " s (" + phaseName(segmenter.phase()) + ")");
  }
  if (segment) rec.mutable_frames()->CopyFrom(segmenter.grasp().frames());
  validateRecording(rec, a.link + " glove stream");
  return rec;
}

void runRecognize(const RecognizeArgs& a) {
  if (a.input.empty() == a.link.empty())
    throw Error("grasp recognize needs exactly one of --input REC and --link URL");
  if (!(a.fraction > 0 && a.fraction <= 1))
    throw Error("--fraction must be in (0, 1], got " + std::to_string(a.fraction));
  GraspRecognizerModel model;
  readProtoFile(a.model, model);
  const auto rec = recognizerFromProto(model, a.model);
  GloveRecording input = a.link.empty() ? readRecording(a.input) : recordFromLink(a);
  if (!a.save.empty()) writeProtoFile(a.save, input);
  if (a.fraction < 1) input = firstFraction(input, a.fraction);
  const GraspMappingTable table = a.mapping.empty() ? defaultGraspMapping() : loadGraspMapping(a.mapping);
  const std::vector<double> scores = rec->scores(input);
  const int best = static_cast<int>(std::max_element(scores.begin(), scores.end()) - scores.begin());
  const std::string grasp = rec->grasps()[static_cast<size_t>(best)];
  const GraspMappingEntry& robot = robotGraspFor(table, grasp);
  json::Object o, s, rg;
  for (size_t i = 0; i < scores.size(); ++i)
    json::set(s, rec->grasps()[i], std::isfinite(scores[i]) ? json::number(scores[i]) : json::null());
  json::set(o, "grasp", json::string(grasp));
  json::set(o, "scores", json::object(s));
  json::set(o, "score_meaning", json::string(rec->scoreMeaning()));
  json::set(o, "method", json::string(rec->method()));
  json::set(o, "robot_grasp", json::string(robot.parallel_jaw()));
  json::set(rg, "parallel_jaw", json::string(robot.parallel_jaw()));
  json::set(rg, "barrett", json::string(robot.barrett()));
  json::set(rg, "robonaut", json::string(robot.robonaut()));
  json::set(o, "robot_grasps", json::object(rg));
  json::set(o, "frames", json::number(input.frames_size()));
  if (!input.grasp().empty()) json::set(o, "label", json::string(input.grasp()));
  std::ostringstream text;
  text << "grasp: " << grasp << "\nrobot grasp: " << robot.parallel_jaw()
       << " (barrett: " << robot.barrett() << ", robonaut: " << robot.robonaut() << ")\n"
       << "scores (" << rec->scoreMeaning() << "):\n";
  for (size_t i = 0; i < scores.size(); ++i) {
    char line[96];
    std::snprintf(line, sizeof line, "  %-20s %12.4f%s\n", rec->grasps()[i].c_str(), scores[i],
                  static_cast<int>(i) == best ? "  <" : "");
    text << line;
  }
  emit(a.json, json::print(o), text.str());
}

// ---- grasp eval ----------------------------------------------------------------------------
struct EvalArgs {
  uint64_t seed = 1;
  int single_per_grasp = 20, multi_train = 10, multi_test = 20;
  std::string intention_grasps = "large_diameter,small_diameter,three_finger_thumb,precision_disc,platform";
  std::string plots;
  int restarts = 6, iterations = 250;
  int clusters = 50, states = 5;
  double emission_floor = 1e-3, emission_smoothing_m = -1;
  int baum_welch_iterations = 15;
  int intention_codebooks = 5;
  bool json = false;
};

json::Value matrixJson(const Eigen::MatrixXi& m) {
  std::vector<json::Value> rows;
  for (int i = 0; i < m.rows(); ++i) {
    std::vector<double> r;
    for (int j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(json::numbers(r));
  }
  return json::array(rows);
}

void runEval(const EvalArgs& a) {
  if (a.single_per_grasp < 4 || a.single_per_grasp % 2)
    throw Error("--single-per-grasp must be even and >= 4 (half train, half test)");
  if (a.multi_train < 2 || a.multi_test < 1) throw Error("--multi-train >= 2 and --multi-test >= 1");
  if (a.restarts < 0 || a.iterations < 0) throw Error("--restarts and --iterations must be >= 0");
  const auto& names = graspTypeNames();
  const std::vector<std::string> intention = parseGraspList(a.intention_grasps);
  if (a.clusters < 2 || a.states < 1) throw Error("--clusters must be >= 2 and --states >= 1");
  if (!(a.emission_floor >= 0 && a.emission_floor * a.clusters < 1))
    throw Error("--emission-floor must be >= 0 and below 1/clusters");
  MethodOptions opt = methodOptions(a.seed, a.clusters, a.states, a.emission_smoothing_m);
  opt.hmm.baum_welch.emission_floor = a.emission_floor;
  if (a.baum_welch_iterations < 1) throw Error("--baum-welch-iterations must be >= 1");
  opt.hmm.baum_welch.max_iterations = a.baum_welch_iterations;
  if (a.intention_codebooks < 1) throw Error("--intention-codebooks must be >= 1");
  opt.intention_codebooks = a.intention_codebooks;
  opt.trajectory.restarts = a.restarts;
  opt.trajectory.iterations = a.iterations;
  opt.trajectory.optimize_weights = a.restarts > 0 && a.iterations > 0;

  // Single user (4.3.6): one person, half the grasps train, half test.
  const uint64_t su = a.seed, m1 = a.seed + 1, m2 = a.seed + 2, m3 = a.seed + 3;
  const int half = a.single_per_grasp / 2;
  const auto single_train = synth(su, names, 0, half);
  const auto single_test = synth(su, names, half, half);
  // Multiple users: two people train, a third tests.
  auto multi_train = synth(m1, names, 0, a.multi_train);
  const auto more = synth(m2, names, 0, a.multi_train);
  multi_train.insert(multi_train.end(), more.begin(), more.end());
  const auto multi_test = synth(m3, names, 0, a.multi_test);

  const SettingReport single = evaluateSetting(single_train, single_test, opt);
  const SettingReport multi = evaluateSetting(multi_train, multi_test, opt);
  std::vector<double> fractions;
  for (int i = 1; i <= 10; ++i) fractions.push_back(i / 10.0);
  const IntentionCurve int_single =
      evaluateIntention(single_train, single_test, intention, fractions, opt);
  const IntentionCurve int_multi =
      evaluateIntention(multi_train, multi_test, intention, fractions, opt);

  // Training-time figure: the ten HMMs against scoring the same training set once.
  const double hmm_s = single.hmm_times.hmms_s, score_s = single.hmm_scoring_s;

  json::Object root;
  std::ostringstream text;
  text << "grasp eval, seed " << a.seed << ": single user user" << su << " (" << half << " train + "
       << half << " test per type); multiple users user" << m1 << " + user" << m2 << " train ("
       << a.multi_train << " each per type), user" << m3 << " tests (" << a.multi_test
       << " per type)\n\n";
  text << "method       single user  multi user   (10 grasp types)\n";
  for (const auto& m : evaluationMethods()) {
    const SettingResult& s = single.methods.at(m);
    const SettingResult& mu = multi.methods.at(m);
    char line[96];
    std::snprintf(line, sizeof line, "%-12s %s       %s\n", m.c_str(), pct(s.rate).c_str(),
                  pct(mu.rate).c_str());
    text << line;
    json::Object mo;
    json::set(mo, "single_user", json::number(s.rate));
    json::set(mo, "multi_user", json::number(mu.rate));
    json::set(mo, "single_user_by_types", json::numbers(s.rate_by_types));
    json::set(mo, "multi_user_by_types", json::numbers(mu.rate_by_types));
    json::set(mo, "single_user_confusion", matrixJson(s.confusion));
    json::set(mo, "multi_user_confusion", matrixJson(mu.confusion));
    json::set(mo, "intention_single_user", json::numbers(int_single.rates.at(m)));
    json::set(mo, "intention_multi_user", json::numbers(int_multi.rates.at(m)));
    if (m == "hmm") {
      json::set(mo, "intention_single_user_per_fraction",
                json::numbers(int_single.rates.at("hmm_per_fraction")));
      json::set(mo, "intention_multi_user_per_fraction",
                json::numbers(int_multi.rates.at("hmm_per_fraction")));
    }
    json::set(root, m, json::object(mo));
  }
  text << "\nrate against number of grasp types (mean over all subsets), single | multi:\n  n   ";
  for (const auto& m : evaluationMethods()) text << m << " (s|m)       ";
  text << "\n";
  for (size_t n = 0; n < single.methods.at("hmm").rate_by_types.size(); ++n) {
    char line[32];
    std::snprintf(line, sizeof line, "  %-3zu ", n + 2);
    text << line;
    for (const auto& m : evaluationMethods())
      text << pct(single.methods.at(m).rate_by_types[n]) << "|"
           << pct(multi.methods.at(m).rate_by_types[n]) << "   ";
    text << "\n";
  }
  text << "\nintention (" << a.intention_grasps << "), rate against grasp completion, single | multi:\n";
  for (size_t i = 0; i < fractions.size(); ++i) {
    char line[32];
    std::snprintf(line, sizeof line, "  %3.0f%% ", 100 * fractions[i]);
    text << line;
    for (const auto& m : evaluationMethods())
      text << m << " " << pct(int_single.rates.at(m)[i]) << "|" << pct(int_multi.rates.at(m)[i]) << "  ";
    text << "hmm_per_fraction " << pct(int_single.rates.at("hmm_per_fraction")[i]) << "|"
         << pct(int_multi.rates.at("hmm_per_fraction")[i]);
    text << "\n";
  }
  text << "\nHMM multi-user confusion (rows true, columns recognized):\n";
  const Eigen::MatrixXi& conf = multi.methods.at("hmm").confusion;
  for (int i = 0; i < conf.rows(); ++i) {
    char line[40];
    std::snprintf(line, sizeof line, "  %-19s", names[static_cast<size_t>(i)].c_str());
    text << line;
    for (int j = 0; j < conf.cols(); ++j) {
      std::snprintf(line, sizeof line, "%4d", conf(i, j));
      text << line;
    }
    text << "\n";
  }
  char tline[256];
  std::snprintf(tline, sizeof tline,
                "\ntraining time (single-user set, %zu recordings): ten HMMs (Baum-Welch) %.4f s, "
                "K-means codebook %.4f s; baseline in the same run: scoring the training set "
                "once with all HMMs %.4f s; ratio training/scoring %.1f\n",
                single_train.size(), hmm_s, single.hmm_times.codebook_s, score_s,
                score_s > 0 ? hmm_s / score_s : 0.0);
  text << tline;
  json::Object selection;
  for (const auto& [name, rep] : std::vector<std::pair<std::string, const SettingReport*>>{
           {"single_user", &single}, {"multi_user", &multi}}) {
    const HmmModelSelection& hs = rep->hmm_selection;
    json::Object so;
    json::set(so, "emission_smoothing_m", json::number(hs.smoothing_m));
    json::set(so, "folds", json::string(hs.folds.empty() ? "none" : hs.folds));
    json::set(so, "fold_count", json::number(hs.fold_count));
    json::set(so, "cv_rate", json::number(hs.cv_rate));
    json::set(so, "cv_posterior", json::number(hs.cv_posterior));
    json::set(selection, name, json::object(so));
    char b[200];
    std::snprintf(b, sizeof b,
                  "HMM emission smoothing, %s: h = %.3f m (%s cross-validation on the training "
                  "set, %d folds: %.1f%% held out right)\n",
                  name.c_str(), hs.smoothing_m, hs.folds.empty() ? "no" : hs.folds.c_str(),
                  hs.fold_count, 100 * hs.cv_rate);
    text << b;
  }
  json::set(root, "hmm_model_selection", json::object(selection));
  text << "trajectory weights (single user, x y z az el roll, then rates):";
  for (double w : single.trajectory_weights) {
    char b[16];
    std::snprintf(b, sizeof b, " %.2f", w);
    text << b;
  }
  text << "\n";

  std::vector<json::Value> gj, ij;
  for (const auto& n : names) gj.push_back(json::string(n));
  for (const auto& n : intention) ij.push_back(json::string(n));
  json::set(root, "grasps", json::array(gj));
  json::set(root, "intention_grasps", json::array(ij));
  json::set(root, "fractions", json::numbers(fractions));
  std::vector<double> types;
  for (int n = 2; n <= 10; ++n) types.push_back(n);
  json::set(root, "types", json::numbers(types));
  json::Object seeds;
  json::set(seeds, "seed", json::number(static_cast<double>(a.seed)));
  json::set(seeds, "single_user", json::number(static_cast<double>(su)));
  json::set(seeds, "multi_train", json::numbers({static_cast<double>(m1), static_cast<double>(m2)}));
  json::set(seeds, "multi_test", json::number(static_cast<double>(m3)));
  json::set(root, "users", json::object(seeds));
  json::Object timing;
  json::set(timing, "hmm_training_s", json::number(hmm_s));
  json::set(timing, "codebook_s", json::number(single.hmm_times.codebook_s));
  json::set(timing, "scoring_pass_s", json::number(score_s));
  json::set(timing, "training_over_scoring", json::number(score_s > 0 ? hmm_s / score_s : 0.0));
  json::set(timing, "training_recordings", json::number(static_cast<double>(single_train.size())));
  json::set(root, "training_time", json::object(timing));
  json::set(root, "trajectory_weights_single_user", json::numbers(single.trajectory_weights));
  json::set(root, "trajectory_cv_rate_single_user", json::number(single.trajectory_cv_rate));

  if (!a.plots.empty()) {
    makeDirs(a.plots);
    const std::vector<std::pair<std::string, const SettingReport*>> settings = {
        {"single_user", &single}, {"multi_user", &multi}};
    for (const auto& [name, rep] : settings) {
      std::vector<PlotSeries> series;
      for (const auto& m : evaluationMethods()) series.push_back({m, rep->methods.at(m).rate_by_types});
      writeLinePlot(a.plots + "/rate_vs_types_" + name + ".png",
                    "Recognition rate, " + name + " (figs. 4.18/4.19)", "number of grasp types",
                    "rate", types, series, 0.0, 1.0);
      writeConfusionPlot(a.plots + "/confusion_hmm_" + name + ".png",
                         "HMM confusion, " + name + " (fig. 4.20)", names,
                         rep->methods.at("hmm").confusion);
    }
    for (const auto& [name, curve] :
         std::vector<std::pair<std::string, const IntentionCurve*>>{{"single_user", &int_single},
                                                                    {"multi_user", &int_multi}}) {
      std::vector<PlotSeries> series;
      for (const auto& m : evaluationMethods()) series.push_back({m, curve->rates.at(m)});
      writeLinePlot(a.plots + "/intention_" + name + ".png",
                    "Intention, five grasp types, " + name + " (fig. 4.21)",
                    "fraction of grasp completion", "rate", fractions, series, 0.0, 1.0);
    }
    text << "plots written to " << a.plots << "\n";
    json::set(root, "plots", json::string(a.plots));
  }
  emit(a.json, json::print(root), text.str());
}

CommandRegistrar reg([](CLI::App& root) {
  auto* glove = root.add_subcommand("glove", "data glove recordings (thesis 4.1.1)");
  glove->require_subcommand(1);
  auto sa = std::make_shared<SynthArgs>();
  auto* synth_cmd = glove->add_subcommand(
      "synth", "emulate people performing the ten grasp types; one recording per grasp at "
               "DIR/<grasp>/<user>_<n>.pb");
  synth_cmd->add_option("--users", sa->users, "number of people (user i has seed S + i)");
  synth_cmd->add_option("--grasps", sa->grasps, "'all' or a comma-separated list of grasp types");
  synth_cmd->add_option("--per-grasp", sa->per_grasp, "recordings per grasp type and user");
  synth_cmd->add_option("--seed", sa->seed, "seed of the first user");
  synth_cmd->add_option("--out", sa->out, "output folder")->required();
  synth_cmd->add_flag("--json", sa->json, "print JSON");
  synth_cmd->callback([sa] { runSynth(*sa); });

  auto* grasp_cmd = root.add_subcommand("grasp", "grasp recognition from the data glove (thesis 4.3)");
  grasp_cmd->require_subcommand(1);
  auto ta = std::make_shared<TrainArgs>();
  auto* train = grasp_cmd->add_subcommand("train", "train a grasp recognizer on a folder of recordings");
  train->add_option("dir", ta->dir, "folder of labelled recordings (as glove synth writes)")->required();
  train->add_option("--method", ta->method, "hmm, trajectory or baseline")
      ->check(CLI::IsMember({"hmm", "trajectory", "baseline"}));
  train->add_option("--out", ta->out, "model file (.pb)")->required();
  train->add_option("--fraction", ta->fraction, "train on the first fraction of every grasp (intention)");
  train->add_option("--seed", ta->seed, "K-means / weight search seed");
  train->add_option("--clusters", ta->clusters, "posture clusters K (hmm)");
  train->add_option("--states", ta->states, "HMM states (hmm)");
  train->add_option("--emission-smoothing-m", ta->emission_smoothing_m,
                    "HMM emission smoothing width h (m); < 0: chosen by cross-validation");
  train->add_flag("--json", ta->json, "print JSON");
  train->callback([ta] { runTrain(*ta); });

  auto ra = std::make_shared<RecognizeArgs>();
  auto* recog = grasp_cmd->add_subcommand("recognize", "recognize the grasp of a recording");
  recog->add_option("--model", ra->model, "model file from grasp train")->required();
  auto* in = recog->add_option("--input", ra->input, "glove recording (.pb)");
  auto* link = recog->add_option("--link", ra->link, "firmware link URL: record the glove stream");
  in->excludes(link);
  recog->add_option("--frames", ra->frames,
                    "with --link: record this many glove samples (30 Hz) as the grasp; "
                    "0 (default): find the grasp by still-hand segmentation");
  recog->add_option("--still-s", ra->still.window_s,
                    "with --link: how long the hand rests before and after a grasp (s)");
  recog->add_option("--still-radius-m", ra->still.radius_m,
                    "with --link: how far a resting sensor may stray (m)");
  recog->add_option("--max-grasp-s", ra->still.max_grasp_s, "with --link: longest grasp (s)");
  recog->add_option("--timeout-s", ra->timeout_s, "with --link: wall time to wait for the grasp");
  recog->add_option("--save", ra->save, "also write the recognized recording to this file");
  recog->add_option("--fraction", ra->fraction, "use only the first fraction of the grasp");
  recog->add_option("--mapping", ra->mapping, "grasp mapping table JSON (default: built-in Table 4.1)");
  recog->add_flag("--json", ra->json, "print JSON");
  recog->callback([ra] { runRecognize(*ra); });

  auto ea = std::make_shared<EvalArgs>();
  auto* eval = grasp_cmd->add_subcommand("eval", "the experiments of thesis 4.3.6 on emulated users");
  eval->add_option("--seed", ea->seed, "user seeds: S single user; S+1, S+2 train and S+3 test (multi)");
  eval->add_option("--single-per-grasp", ea->single_per_grasp, "single-user grasps per type (half train)");
  eval->add_option("--multi-train", ea->multi_train, "grasps per type by each training user");
  eval->add_option("--multi-test", ea->multi_test, "grasps per type by the test user");
  eval->add_option("--intention-grasps", ea->intention_grasps, "the five types of the intention curve");
  eval->add_option("--intention-codebooks", ea->intention_codebooks,
                   "K-means codebooks per kind of member of the HMM intention recognizer (1 = "
                   "one prefix and one full-grasp HMM recognizer)");
  eval->add_option("--restarts", ea->restarts, "threshold-accepting weight sets (0: all weights 1)");
  eval->add_option("--iterations", ea->iterations, "threshold-accepting steps per weight set");
  eval->add_option("--clusters", ea->clusters, "posture clusters K of the HMM recognizer");
  eval->add_option("--states", ea->states, "states per grasp HMM");
  eval->add_option("--emission-floor", ea->emission_floor, "Baum-Welch emission floor");
  eval->add_option("--emission-smoothing-m", ea->emission_smoothing_m,
                   "HMM emission smoothing width h (m); < 0: chosen by cross-validation");
  eval->add_option("--baum-welch-iterations", ea->baum_welch_iterations, "most Baum-Welch iterations");
  eval->add_option("--plots", ea->plots, "write PNG figures into this folder");
  eval->add_flag("--json", ea->json, "print JSON");
  eval->callback([ea] { runEval(*ea); });
});

}  // namespace
}  // namespace apprentice::cli
