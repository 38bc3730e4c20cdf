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
#include "host/cli/report_output.h"
#include "host/cli/synthetic_sources.h"
#include "common/error.h"
#include "common/files.h"
#include "host/grasp/evaluation.h"
#include "host/grasp/grasp_eval.h"
#include "host/grasp/grasp_mapping.h"
#include "host/grasp/grasp_type.h"
#include "host/grasp/recording.h"
#include "host/grasp/segmentation.h"
#include "host/link/glove_stream.h"
#include "host/link/link_client.h"
#include "proto/grasp_report.pb.h"
#include "sim/human_hand/human_hand.h"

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
  GloveSynthReport r;
  r.set_out(a.out);
  for (int u = 0; u < a.users; ++u) {
    const uint64_t seed = a.seed + static_cast<uint64_t>(u);
    const auto recs = emulatedRecordings(seed, grasps, 0, a.per_grasp);
    for (size_t i = 0; i < recs.size(); ++i) {
      const int n = static_cast<int>(i % static_cast<size_t>(a.per_grasp));
      const std::string dir = a.out + "/" + recs[i].grasp();
      makeDirs(dir);
      writeProtoFile(dir + "/" + recs[i].user() + "_" + std::to_string(n) + ".pb", recs[i]);
      r.set_recordings(r.recordings() + 1);
    }
    r.add_users(sim::HumanUser::fromSeed(seed).name());
  }
  std::ostringstream text;
  text << "wrote " << r.recordings() << " recordings (" << a.users << " user(s) x " << grasps.size()
       << " grasp types x " << a.per_grasp << ") to " << a.out;
  printReport(r, a.json, text.str());
}

// ---- grasp train ---------------------------------------------------------------------------
struct TrainArgs {
  std::string dir, method = "hmm", out;
  double fraction = 1.0;
  uint64_t seed = 1;
  HmmSettings hmm;
  bool json = false;
};

void checkFraction(double fraction) {
  if (!(fraction > 0 && fraction <= 1))
    throw Error("--fraction must be in (0, 1], got " + std::to_string(fraction));
}

void runTrain(const TrainArgs& a) {
  checkFraction(a.fraction);
  const MethodOptions options = methodOptions(a.seed, a.hmm);
  std::vector<GloveRecording> recs = readRecordingFolder(a.dir);
  if (a.fraction < 1)
    for (auto& r : recs) r = firstFraction(r, a.fraction);
  const auto t0 = std::chrono::steady_clock::now();
  const auto rec = trainRecognizer(a.method, recs, options);
  const double train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  GraspRecognizerModel model = rec->toProto();
  model.set_fraction(a.fraction);
  writeProtoFile(a.out, model);
  GraspTrainReport r;
  r.set_method(a.method);
  r.set_recordings(static_cast<uint32_t>(recs.size()));
  for (const auto& g : rec->grasps()) r.add_grasps(g);
  r.set_train_s(train_s);
  r.set_out(a.out);
  std::ostringstream text;
  text << "trained " << a.method << " on " << recs.size() << " recordings of "
       << rec->grasps().size() << " grasp types in " << train_s << " s -> " << a.out;
  if (const auto* h = dynamic_cast<const HmmGraspRecognizer*>(rec.get())) {
    r.set_emission_smoothing_m(h->emissionSmoothing());
    text << " (emission smoothing h = " << h->emissionSmoothing() << " m)";
  }
  printReport(r, a.json, text.str());
}

// ---- grasp recognize -----------------------------------------------------------------------
struct RecognizeArgs {
  std::string model, input, link, mapping, save, key;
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
  link::LinkClient client(link::linkOptionsWithKey(a.key));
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
  checkFraction(a.fraction);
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
  GraspRecognizeReport r;
  r.set_grasp(grasp);
  for (size_t i = 0; i < scores.size(); ++i) {
    google::protobuf::Value& v = (*r.mutable_scores())[rec->grasps()[i]];
    if (std::isfinite(scores[i])) v.set_number_value(scores[i]);
    else v.set_null_value(google::protobuf::NULL_VALUE);
  }
  r.set_score_meaning(rec->scoreMeaning());
  r.set_method(rec->method());
  r.set_robot_grasp(robot.parallel_jaw());
  r.mutable_robot_grasps()->set_parallel_jaw(robot.parallel_jaw());
  r.mutable_robot_grasps()->set_barrett(robot.barrett());
  r.mutable_robot_grasps()->set_robonaut(robot.robonaut());
  r.set_frames(static_cast<uint32_t>(input.frames_size()));
  if (!input.grasp().empty()) r.set_label(input.grasp());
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
  printReport(r, a.json, text.str());
}

// ---- grasp eval ----------------------------------------------------------------------------
std::string join(const google::protobuf::RepeatedPtrField<std::string>& items, const char* sep) {
  std::string s;
  for (const auto& x : items) s += (s.empty() ? "" : sep) + x;
  return s;
}

const GraspMethodReport& methodOf(const GraspEvalReport& r, const std::string& m) {
  return m == "hmm" ? r.hmm() : m == "trajectory" ? r.trajectory() : r.baseline();
}

std::string evalText(const GraspEvalReport& r) {
  const GraspEvalUsers& u = r.users();
  const size_t types = static_cast<size_t>(std::max(1, r.grasps_size()));
  const unsigned per_type = r.training_time().training_recordings() / types;
  std::ostringstream text;
  text << "grasp eval, seed " << u.seed() << ": single user user" << u.single_user() << " (" << per_type
       << " train + " << per_type << " test per type); multiple users user" << u.multi_train(0) << " + user"
       << u.multi_train(1) << " train, user" << u.multi_test() << " tests\n";
  if (r.has_styled_users()) {
    const GraspEvalStyledUsers& st = r.styled_users();
    char line[200];
    std::snprintf(line, sizeof line,
                  "styled users: style configuration %u, %u ways per type, time-stamp jitter %.1f ms, "
                  "%.0f%% of samples lost, sensor noise x%.2f-%.2f per sensor\n",
                  st.style_seed(), st.ways_per_grasp(), 1e3 * st.time_jitter_s(), 100 * st.drop_probability(),
                  st.sensor_noise_min(), st.sensor_noise_max());
    text << line;
  }
  text << "\n";
  text << "method       single user  multi user   (10 grasp types)\n";
  for (const auto& m : evaluationMethods()) {
    char line[96];
    std::snprintf(line, sizeof line, "%-12s %s       %s\n", m.c_str(), pct(methodOf(r, m).single_user()).c_str(),
                  pct(methodOf(r, m).multi_user()).c_str());
    text << line;
  }
  text << "\nrate against number of grasp types (mean over all subsets), single | multi:\n  n   ";
  for (const auto& m : evaluationMethods()) text << m << " (s|m)       ";
  text << "\n";
  for (int n = 0; n < r.hmm().single_user_by_types_size() && n < r.types_size(); ++n) {
    char line[32];
    std::snprintf(line, sizeof line, "  %-3u ", r.types(n));
    text << line;
    for (const auto& m : evaluationMethods())
      text << pct(methodOf(r, m).single_user_by_types(n)) << "|" << pct(methodOf(r, m).multi_user_by_types(n)) << "   ";
    text << "\n";
  }
  text << "\nintention (" << join(r.intention_grasps(), ",") << "), rate against grasp completion, single | multi:\n";
  const IntentionPerFraction& pf = r.hmm().per_fraction();
  for (int i = 0; i < r.fractions_size(); ++i) {
    char line[32];
    std::snprintf(line, sizeof line, "  %3.0f%% ", 100 * r.fractions(i));
    text << line;
    for (const auto& m : evaluationMethods())
      text << m << " " << pct(methodOf(r, m).intention_single_user(i)) << "|"
           << pct(methodOf(r, m).intention_multi_user(i)) << "  ";
    text << "hmm_per_fraction " << pct(pf.intention_single_user_per_fraction(i)) << "|"
         << pct(pf.intention_multi_user_per_fraction(i)) << "\n";
  }
  text << "\nHMM multi-user confusion (rows true, columns recognized):\n";
  const auto& conf = r.hmm().multi_user_confusion();
  for (int i = 0; i < conf.values_size() && i < r.grasps_size(); ++i) {
    char line[40];
    std::snprintf(line, sizeof line, "  %-19s", r.grasps(i).c_str());
    text << line;
    for (const auto& c : conf.values(i).list_value().values()) {
      std::snprintf(line, sizeof line, "%4d", static_cast<int>(c.number_value()));
      text << line;
    }
    text << "\n";
  }
  const GraspTrainingTime& t = r.training_time();
  char tline[256];
  std::snprintf(tline, sizeof tline,
                "\ntraining time (single-user set, %u recordings): ten HMMs (Baum-Welch) %.4f s, "
                "K-means codebook %.4f s; baseline in the same run: scoring the training set "
                "once with all HMMs %.4f s; ratio training/scoring %.1f\n",
                t.training_recordings(), t.hmm_training_s(), t.codebook_s(), t.scoring_pass_s(),
                t.training_over_scoring());
  text << tline;
  for (const auto& [name, hs] : {std::pair<std::string, const HmmSelectionReport*>{"single_user", &r.hmm_model_selection().single_user()},
                                 {"multi_user", &r.hmm_model_selection().multi_user()}}) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "HMM emission smoothing, %s: h = %.3f m (%s cross-validation on the training "
                  "set, %u folds: %.1f%% held out right)\n",
                  name.c_str(), hs->emission_smoothing_m(), hs->folds() == "none" ? "no" : hs->folds().c_str(),
                  hs->fold_count(), 100 * hs->cv_rate());
    text << b;
  }
  text << "trajectory weights (single user, x y z az el roll, then rates):";
  for (double w : r.trajectory_weights_single_user()) {
    char b[16];
    std::snprintf(b, sizeof b, " %.2f", w);
    text << b;
  }
  text << "\n";
  if (r.has_plots()) text << "plots written to " << r.plots() << "\n";
  return text.str();
}

struct EvalArgs {
  GraspEvalOptions options;
  std::string plots;
  bool json = false;
  bool styled = false;        // users differing in style (sim/human_hand/grasp_style.h)
  sim::StyleConfig styles;    // their configuration
};

void runEval(const EvalArgs& a) {
  GraspEvalOptions options = a.options;
  RecordingSource source = emulatedRecordings;
  if (a.styled) {
    if (a.styles.style_seed > UINT32_MAX) throw Error("--style-seed must be at most " + std::to_string(UINT32_MAX));
    const uint64_t s = options.seed;
    options.styled_users = styledUsersReport(a.styles, {s, s + 1, s + 2, s + 3});
    source = styledRecordingSource(a.styles);
  }
  GraspEvalReport r = evaluateGrasps(options, source);
  if (!a.plots.empty()) {
    writeGraspEvalPlots(r, a.plots);
    r.set_plots(a.plots);
  }
  printReport(r, a.json, evalText(r));
}

// --clusters, --states and --emission-smoothing-m of the HMM recognizer.
void addHmmOptions(CLI::App* c, HmmSettings& hmm) {
  c->add_option("--clusters", hmm.clusters, "posture clusters K of the HMM recognizer");
  c->add_option("--states", hmm.states, "states per grasp HMM");
  c->add_option("--emission-smoothing-m", hmm.emission_smoothing_m,
                "HMM emission smoothing width h (m); < 0: chosen by cross-validation");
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

  auto* grasp_cmd = subcommandGroup(root, "grasp", kGraspHelp);
  auto ta = std::make_shared<TrainArgs>();
  auto* train = grasp_cmd->add_subcommand("train", "train a grasp recognizer on a folder of recordings");
  train->add_option("dir", ta->dir, "folder of labelled recordings (as glove synth writes)")->required();
  train->add_option("--method", ta->method, "hmm, trajectory or baseline")
      ->check(CLI::IsMember({"hmm", "trajectory", "baseline"}));
  train->add_option("--out", ta->out, "model file (.pb)")->required();
  train->add_option("--fraction", ta->fraction, "train on the first fraction of every grasp (intention)");
  train->add_option("--seed", ta->seed, "K-means / weight search seed");
  addHmmOptions(train, ta->hmm);
  train->add_flag("--json", ta->json, "print JSON");
  train->callback([ta] { runTrain(*ta); });

  auto ra = std::make_shared<RecognizeArgs>();
  auto* recog = grasp_cmd->add_subcommand("recognize", "recognize the grasp of a recording");
  recog->add_option("--model", ra->model, "model file from grasp train")->required();
  auto* in = recog->add_option("--input", ra->input, "glove recording (.pb)");
  auto* link = recog->add_option("--link", ra->link, "firmware link URL: record the glove stream");
  in->excludes(link);
  recog->add_option("--key", ra->key, "with --link: pre-shared link key file (hex, mode 0600)")->needs(link);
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
  GraspEvalOptions& eo = ea->options;
  auto* eval = grasp_cmd->add_subcommand("eval", "the experiments of thesis 4.3.6 on emulated users");
  eval->add_option("--seed", eo.seed, "user seeds: S single user; S+1, S+2 train and S+3 test (multi)");
  eval->add_option("--single-per-grasp", eo.single_per_grasp, "single-user grasps per type (half train)");
  eval->add_option("--multi-train", eo.multi_train, "grasps per type by each training user");
  eval->add_option("--multi-test", eo.multi_test, "grasps per type by the test user");
  eval->add_option("--intention-grasps", eo.intention_grasps, "the five types of the intention curve");
  eval->add_option("--intention-codebooks", eo.intention_codebooks,
                   "K-means codebooks per kind of member of the HMM intention recognizer (1 = "
                   "one prefix and one full-grasp HMM recognizer)");
  eval->add_option("--restarts", eo.restarts, "threshold-accepting weight sets (0: all weights 1)");
  eval->add_option("--iterations", eo.iterations, "threshold-accepting steps per weight set");
  addHmmOptions(eval, eo.hmm);
  eval->add_option("--emission-floor", eo.emission_floor, "Baum-Welch emission floor");
  eval->add_option("--baum-welch-iterations", eo.baum_welch_iterations, "most Baum-Welch iterations");
  eval->add_option("--plots", ea->plots, "write PNG figures into this folder");
  eval->add_flag("--json", ea->json, "print JSON");
  auto* styled = eval->add_flag("--styled", ea->styled,
                 "users that differ in style: each performs every type in one of several ways, "
                 "with their own noise per sensor and time-stamp jitter");
  eval->add_option("--style-seed", ea->styles.style_seed,
                   "with --styled: the style configuration (draws the catalog of ways; 1 is the "
                   "development configuration, see docs/grasp.md)")->needs(styled);
  eval->add_option("--ways-per-grasp", ea->styles.ways_per_grasp, "with --styled: ways to perform each type")->needs(styled);
  eval->add_option("--time-jitter-s", ea->styles.time_jitter_s,
                   "with --styled: std of each sample instant around the 1/30 s grid (s)")->needs(styled);
  eval->add_option("--drop-probability", ea->styles.drop_probability, "with --styled: chance a sample is lost")->needs(styled);
  eval->callback([ea] { runEval(*ea); });
});

}  // namespace
}  // namespace apprentice::cli
