// `apprentice grasp map train|eval`: the neural grasp mapping (thesis 4.1.2-4.1.4) from the data
// glove's fingertip sensors to the Barrett, DLR or Robonaut hand, trained on emulated users'
// hand postures and scored by the RMS joint error on postures of held-out users (4.1.3).
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "common/files.h"
#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "host/cli/synthetic_sources.h"
#include "host/grasp/neural_grasp_map.h"
#include "host/grasp/robot_hand_kinematics.h"
#include "proto/grasp_map.pb.h"

namespace apprentice::cli {
namespace {

using namespace apprentice::grasp;

// The data sets (docs/grasp_mapping_net.md). Training: users S .. S+19 of --seed S, each showing
// the seven postures of 4.1.3, 20 postures with each finger closed by its own random amount and
// 10 final grasp postures (740 pairs). Held out: users 1001 .. 1010, never trained on, each with
// the seven, 40 random and 10 grasp postures (570).
constexpr int kTrainingUsers = 20, kTrainingRandomPostures = 20;
constexpr uint64_t kHeldOutFirst = 1001, kHeldOutLast = 1010;
constexpr int kHeldOutRandomPostures = 40, kGraspPostures = 10;

std::vector<uint64_t> trainingUsers(uint64_t seed) {
  std::vector<uint64_t> users;
  for (int i = 0; i < kTrainingUsers; ++i) users.push_back(seed + static_cast<uint64_t>(i));
  for (uint64_t u : users)
    if (u >= kHeldOutFirst && u <= kHeldOutLast)
      throw Error("--seed " + std::to_string(seed) + ": training users " + std::to_string(seed) + ".." +
                  std::to_string(seed + kTrainingUsers - 1) + " would include the held-out users " +
                  std::to_string(kHeldOutFirst) + ".." + std::to_string(kHeldOutLast));
  if (seed > UINT32_MAX - kTrainingUsers) throw Error("--seed must be at most " + std::to_string(UINT32_MAX - kTrainingUsers));
  return users;
}

std::vector<GraspMapSample> postures(const std::vector<uint64_t>& users, int random) {
  std::vector<GraspMapSample> all;
  for (uint64_t u : users)
    for (auto& s : mappingPostures(u, true, random, kGraspPostures)) all.push_back(s);
  return all;
}

struct TrainArgs {
  std::string hand, out;
  uint64_t seed = 1;
  GraspMapTrainOptions options;
  bool object_size = false;  // the 10th input (4.1.4)
  bool json = false;
};

// Trains the hand's network on the training users of seed; with object_size, the object's size
// (0 for a free posture) is a 10th input (4.1.4).
GraspMapNetwork train(const std::string& hand_name, uint64_t seed, const GraspMapTrainOptions& options,
                      bool object_size, double* train_s) {
  const RobotHandModel hand = robotHand(hand_name);
  const std::vector<uint64_t> users = trainingUsers(seed);
  const HumanToRobotCorrespondence correspondence(hand, mappingHumanReference());
  const GraspMapPairs pairs = makeGraspMapPairs(correspondence, postures(users, kTrainingRandomPostures), object_size);
  const auto t0 = std::chrono::steady_clock::now();
  TrainedGraspMap t = trainGraspMap(hand, pairs, options);
  if (train_s) *train_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (uint64_t u : users) t.model.mutable_training()->add_user_seeds(static_cast<uint32_t>(u));
  return t.model;
}

void runTrain(const TrainArgs& a) {
  double train_s = 0;
  const GraspMapNetwork model = train(a.hand, a.seed, a.options, a.object_size, &train_s);
  writeProtoFile(a.out, model);
  GraspMapTrainReport r;
  r.set_hand(model.hand());
  r.set_out(a.out);
  r.set_samples(model.training().samples());
  r.mutable_user_seeds()->CopyFrom(model.training().user_seeds());
  r.set_hidden(model.hidden());
  r.set_joints(static_cast<uint32_t>(model.joints_size()));
  r.set_train_rms_deg(model.training().train_rms_deg());
  r.set_train_s(train_s);
  char text[256];
  std::snprintf(text, sizeof text,
                "trained the %s grasp map (%d inputs, %u hidden, %d joints) on %u postures of users %llu..%llu in "
                "%.2f s: training RMS %.3f deg -> %s",
                model.hand().c_str(), model.inputs_size(), model.hidden(), model.joints_size(), model.training().samples(),
                static_cast<unsigned long long>(a.seed), static_cast<unsigned long long>(a.seed + kTrainingUsers - 1),
                train_s, model.training().train_rms_deg(), a.out.c_str());
  printReport(r, a.json, text);
}

struct EvalArgs {
  std::string hand, model;
  uint64_t seed = 1;
  GraspMapTrainOptions options;
  bool object_size = false;
  bool json = false;
};

void runEval(const EvalArgs& a) {
  const RobotHandModel hand = robotHand(a.hand);  // an unknown hand first, before any work
  GraspMapNetwork model;
  if (a.model.empty()) {
    model = train(a.hand, a.seed, a.options, a.object_size, nullptr);
  } else {
    model = loadGraspMapNetwork(a.model, a.hand);
    for (uint32_t u : model.training().user_seeds())
      if (u >= kHeldOutFirst && u <= kHeldOutLast)
        throw Error(a.model + ": trained on user " + std::to_string(u) + ", one of the held-out users " +
                    std::to_string(kHeldOutFirst) + ".." + std::to_string(kHeldOutLast));
  }
  std::vector<uint64_t> users;
  for (uint64_t u = kHeldOutFirst; u <= kHeldOutLast; ++u) users.push_back(u);
  const HumanToRobotCorrespondence correspondence(hand, mappingHumanReference());
  const GraspMapPairs pairs = makeGraspMapPairs(correspondence, postures(users, kHeldOutRandomPostures), model.object_size_input());
  const GraspMapError e = graspMapError(model, pairs);
  GraspMapEvalReport r;
  r.set_hand(a.hand);
  r.set_model(a.model);
  for (uint64_t u : users) r.add_user_seeds(static_cast<uint32_t>(u));
  r.set_postures(static_cast<uint32_t>(pairs.inputs.rows()));
  r.set_rms_deg(e.rms_deg);
  r.set_thesis_rms_deg(thesisRmsDeg(a.hand));
  for (int j = 0; j < model.joints_size(); ++j) {
    GraspMapJointError* je = r.add_joints();
    je->set_joint(model.joints(j));
    je->set_rms_deg(e.per_joint_rms_deg[static_cast<size_t>(j)]);
  }
  r.mutable_training_user_seeds()->CopyFrom(model.training().user_seeds());
  std::ostringstream text;
  char line[160];
  std::snprintf(line, sizeof line, "%s grasp map on %u held-out postures of users %llu..%llu: RMS joint error %.3f deg (thesis %.2f)\n",
                a.hand.c_str(), r.postures(), static_cast<unsigned long long>(kHeldOutFirst),
                static_cast<unsigned long long>(kHeldOutLast), e.rms_deg, r.thesis_rms_deg());
  text << line;
  for (const auto& je : r.joints()) {
    std::snprintf(line, sizeof line, "  %-18s %7.3f deg\n", je.joint().c_str(), je.rms_deg());
    text << line;
  }
  std::string t = text.str();
  t.pop_back();
  printReport(r, a.json, t);
}

void addTrainOptions(CLI::App* c, GraspMapTrainOptions& o) {
  c->add_option("--hidden", o.hidden, "hidden neurons (default 16, 24, 24 for barrett, dlr, robonaut; the thesis had 4, 11, 12)");
  c->add_option("--method", o.method, "rprop (resilient back-propagation) or backprop")
      ->check(CLI::IsMember({"rprop", "backprop"}));
  c->add_option("--iterations", o.max_iterations, "most training epochs")->capture_default_str();
}

CommandRegistrar reg([](CLI::App& root) {
  CLI::App* grasp_cmd = subcommandGroup(root, "grasp", kGraspHelp);
  auto* map = grasp_cmd->add_subcommand("map", "the neural grasp mapping from the glove to a robot hand (thesis 4.1.2-4.1.4)");
  map->require_subcommand(1);

  auto ta = std::make_shared<TrainArgs>();
  auto* train_cmd = map->add_subcommand("train", "train the mapping network of a robot hand on emulated users' postures");
  train_cmd->add_option("--hand", ta->hand, "barrett, dlr or robonaut")->required();
  train_cmd->add_option("--out", ta->out, "model file (.pb)")->required();
  train_cmd->add_option("--seed", ta->seed, "training users S .. S+19")->capture_default_str();
  addTrainOptions(train_cmd, ta->options);
  train_cmd->add_flag("--object-size", ta->object_size, "a 10th input: the grasped object's size (thesis 4.1.4)");
  train_cmd->add_flag("--json", ta->json, "print JSON");
  train_cmd->callback([ta] { runTrain(*ta); });

  auto ea = std::make_shared<EvalArgs>();
  auto* eval = map->add_subcommand("eval", "RMS joint error of the mapping on held-out users 1001..1010 (thesis 4.1.3)");
  eval->add_option("--hand", ea->hand, "barrett, dlr or robonaut")->required();
  auto* model = eval->add_option("--model", ea->model, "model file from grasp map train (default: train one now)");
  eval->add_option("--seed", ea->seed, "without --model: training users S .. S+19")->excludes(model);
  addTrainOptions(eval, ea->options);
  eval->add_flag("--object-size", ea->object_size, "without --model: train with the object size as a 10th input")
      ->excludes(model);
  eval->add_flag("--json", ea->json, "print JSON");
  eval->callback([ea] { runEval(*ea); });
});

}  // namespace
}  // namespace apprentice::cli
