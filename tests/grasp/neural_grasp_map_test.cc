// The neural grasp mapping (thesis 4.1.2-4.1.4): the human-to-robot finger correspondence and
// its fitted training pairs, the trained network and its scaling, the model file, and the
// firmware's forward pass against OpenCV's predict.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "common/error.h"
#include "common/files.h"
#include "firmware/core/grasp_map_net.h"
#include "host/cli/synthetic_sources.h"
#include "host/grasp/features.h"
#include "host/grasp/neural_grasp_map.h"
#include "tests/grasp/grasp_map_params.h"

namespace apprentice::grasp {
namespace {

std::vector<GraspMapSample> trainingPostures(uint64_t first_user, int users) {
  std::vector<GraspMapSample> all;
  for (int u = 0; u < users; ++u)
    for (auto& s : cli::mappingPostures(first_user + static_cast<uint64_t>(u), true, 40, 10)) all.push_back(s);
  return all;
}

// One trained network per hand, shared by the tests (training takes a moment).
const TrainedGraspMap& trained(const std::string& hand) {
  static std::map<std::string, TrainedGraspMap> nets;
  auto it = nets.find(hand);
  if (it == nets.end()) {
    const HumanToRobotCorrespondence c(robotHand(hand), cli::mappingHumanReference());
    GraspMapTrainOptions o;
    o.max_iterations = 3000;
    it = nets.emplace(hand, trainGraspMap(c.hand(), makeGraspMapPairs(c, trainingPostures(1, 3), false), o)).first;
  }
  return it->second;
}

// The scaled fingertips coincide for the open hand; a closed human hand closes every robot
// finger well past half way (a closed human thumb is less curled than a closed finger: the
// Barrett's finger 3 and the DLR thumb close least, to about half of their range).
TEST(GraspMapCorrespondence, OpenAndClosedHumanHandsGiveAnOpenAndAClosedRobotHand) {
  const HumanHandReference ref = cli::mappingHumanReference();
  for (const auto& name : robotHandNames()) {
    const HumanToRobotCorrespondence c(robotHand(name), ref);
    const RobotHandModel& h = c.hand();
    const GloveFingertips open{ref[0].open_tip_m, ref[1].open_tip_m, ref[2].open_tip_m};
    const GloveFingertips closed{ref[0].closed_tip_m, ref[1].closed_tip_m, ref[2].closed_tip_m};
    for (const FingertipTarget& t : c.targets(open))
      EXPECT_LT((t.position_m - h.fingertip(t.finger, h.openPosture())).norm(), 1e-12) << name;
    EXPECT_LT((c.fittedJoints(open) - h.openPosture()).cwiseAbs().maxCoeff(), 1e-6) << name;
    const Eigen::VectorXd q = c.fittedJoints(closed);
    for (const RobotFinger& f : h.fingers)
      for (const FingerLink& l : f.links) {
        if (l.dof < 0) continue;
        const HandDof& d = h.dofs[static_cast<size_t>(l.dof)];
        EXPECT_GT(q(l.dof), d.open_rad + 0.45 * (d.closed_rad - d.open_rad)) << name << " " << d.name;
      }
  }
}

// The seven training postures of 4.1.3 on the Barrett hand: closing one human finger closes
// its robot finger (half-closed in between) and leaves the others open.
TEST(GraspMapCorrespondence, EachHumanFingerDrivesItsBarrettFinger) {
  const HumanToRobotCorrespondence c(barrettHand(), cli::mappingHumanReference());
  const auto seven = cli::mappingPostures(1, true, 0, 0);
  ASSERT_EQ(seven.size(), 7u);
  const int joint_of[3] = {3, 1, 2};  // thumb -> f3, index -> f1, little -> f2
  const Eigen::VectorXd open = c.fittedJoints(seven[0].tips);
  for (int f = 0; f < 3; ++f) {
    const Eigen::VectorXd full = c.fittedJoints(seven[static_cast<size_t>(1 + f)].tips);
    const Eigen::VectorXd half = c.fittedJoints(seven[static_cast<size_t>(4 + f)].tips);
    const int j = joint_of[f];
    EXPECT_GT(full(j), open(j) + 1.0) << "finger " << f;  // more than 57 deg of closing
    EXPECT_GT(half(j), open(j) + 0.3) << "finger " << f;
    EXPECT_LT(half(j), full(j) - 0.3) << "finger " << f;
    for (int other = 1; other <= 3; ++other) {
      if (other != j) {
        EXPECT_NEAR(full(other), open(other), 1e-4) << "finger " << f << " moved joint " << other;
      }
    }
  }
}

TEST(GraspMapCorrespondence, ALittleFingerDrivesEveryRobotFingerAssignedToIt) {
  const auto seven = cli::mappingPostures(2, true, 0, 0);
  const HumanToRobotCorrespondence c(robonautHand(), cli::mappingHumanReference());
  const Eigen::VectorXd open = c.fittedJoints(seven[0].tips), little = c.fittedJoints(seven[3].tips);
  for (const char* j : {"middle_proximal", "ring_proximal", "little_proximal"}) {
    int d = 0;
    while (c.hand().dofs[static_cast<size_t>(d)].name != j) ++d;
    EXPECT_GT(little(d), open(d) + 0.8) << j;
  }
}

TEST(GraspMapNetwork, InputsAndJointsAreScaledToMinusOneOne) {
  const HumanToRobotCorrespondence c(dlrHand(), cli::mappingHumanReference());
  const GraspMapPairs pairs = makeGraspMapPairs(c, trainingPostures(1, 3), false);
  const GraspMapNetwork& m = trained("dlr").model;
  ASSERT_EQ(m.inputs_size(), 9);
  for (int i = 0; i < 9; ++i) {
    EXPECT_DOUBLE_EQ(m.input_min(i), pairs.inputs.col(i).minCoeff()) << i;
    EXPECT_DOUBLE_EQ(m.input_max(i), pairs.inputs.col(i).maxCoeff()) << i;
  }
  const std::vector<int> mapped = c.hand().mappedDofs();
  ASSERT_EQ(m.joints_size(), static_cast<int>(mapped.size()));
  for (int j = 0; j < m.joints_size(); ++j) {
    EXPECT_EQ(m.joint_min_rad(j), c.hand().dofs[static_cast<size_t>(mapped[static_cast<size_t>(j)])].mapping_min_rad);
    EXPECT_EQ(m.joint_max_rad(j), c.hand().dofs[static_cast<size_t>(mapped[static_cast<size_t>(j)])].mapping_max_rad);
  }
  EXPECT_EQ(m.hidden(), 24u);  // the default DLR network (the thesis's had 11)
}

// Trained briefly (3000 epochs on 3 users), the network is several times better on its training
// pairs than the best constant answer (every joint at its mean).
TEST(GraspMapNetwork, LearnsItsTrainingPairs) {
  for (const auto& name : robotHandNames()) {
    const HumanToRobotCorrespondence c(robotHand(name), cli::mappingHumanReference());
    const GraspMapPairs pairs = makeGraspMapPairs(c, trainingPostures(1, 3), false);
    const Eigen::MatrixXd centred = pairs.joints_rad.rowwise() - pairs.joints_rad.colwise().mean();
    const double constant_rms_deg = std::sqrt(centred.squaredNorm() / static_cast<double>(centred.size())) * 180 / M_PI;
    const GraspMapNetwork& m = trained(name).model;
    EXPECT_NEAR(m.training().train_rms_deg(), graspMapError(m, pairs).rms_deg, 1e-9) << name;
    EXPECT_LT(m.training().train_rms_deg(), constant_rms_deg / 4) << name << " (constant " << constant_rms_deg << ")";
  }
}

TEST(GraspMapNetwork, HostForwardPassEqualsOpenCvPredict) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.1, 1.1);
  for (const auto& name : robotHandNames()) {
    const TrainedGraspMap& t = trained(name);
    for (int k = 0; k < 200; ++k) {
      Eigen::VectorXd x(9);
      for (int i = 0; i < 9; ++i) x(i) = t.model.input_min(i) + u(rng) * (t.model.input_max(i) - t.model.input_min(i));
      EXPECT_LT((predictGraspMap(t.model, x) - predictGraspMapOpenCv(t, x)).cwiseAbs().maxCoeff(), 1e-12) << name;
    }
  }
}

TEST(GraspMapNetwork, FirmwareForwardPassEqualsOpenCvPredictWithin1e5) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& name : robotHandNames()) {
    const TrainedGraspMap& t = trained(name);
    fw::GraspMapNet net;
    ASSERT_EQ(net.load(test::firmwareParams(t.model)), hal::Status::kOk) << name;
    ASSERT_EQ(net.joints(), t.model.joints_size());
    double worst = 0;
    for (int k = 0; k < 1000; ++k) {
      Eigen::VectorXd x(9);
      float xf[9], q[fw::GraspMapNetParams::kMaxJoints];
      for (int i = 0; i < 9; ++i) {
        xf[i] = static_cast<float>(t.model.input_min(i) + u(rng) * (t.model.input_max(i) - t.model.input_min(i)));
        x(i) = xf[i];
      }
      ASSERT_EQ(net.forward(xf, q), hal::Status::kOk);
      const Eigen::VectorXd want = predictGraspMapOpenCv(t, x);
      for (int j = 0; j < net.joints(); ++j) worst = std::max(worst, std::abs(q[j] - want(j)));
    }
    EXPECT_LT(worst, 1e-5) << name;
  }
}

// 4.1.4: the object size as a 10th input, through to the firmware.
TEST(GraspMapNetwork, TheObjectSizeIsATenthInput) {
  const HumanToRobotCorrespondence c(barrettHand(), cli::mappingHumanReference());
  const auto samples = trainingPostures(1, 2);
  const GraspMapPairs pairs = makeGraspMapPairs(c, samples, true);
  ASSERT_EQ(pairs.inputs.cols(), 10);
  double largest = 0;
  for (int r = 0; r < pairs.inputs.rows(); ++r) {
    EXPECT_EQ(pairs.inputs(r, 9), samples[static_cast<size_t>(r)].object_size_m);
    largest = std::max(largest, pairs.inputs(r, 9));
  }
  EXPECT_GT(largest, 0.02);  // the grasp postures hold objects
  GraspMapTrainOptions o;
  o.max_iterations = 500;
  const TrainedGraspMap t = trainGraspMap(c.hand(), pairs, o);
  EXPECT_TRUE(t.model.object_size_input());
  ASSERT_EQ(t.model.inputs_size(), 10);
  EXPECT_EQ(t.model.inputs(9), "object_size_m");
  fw::GraspMapNet net;
  ASSERT_EQ(net.load(test::firmwareParams(t.model)), hal::Status::kOk);
  EXPECT_EQ(net.inputs(), 10);
  float x[10], q[fw::GraspMapNetParams::kMaxJoints];
  Eigen::VectorXd xd(10);
  for (int i = 0; i < 10; ++i) {
    x[i] = static_cast<float>(0.3 * t.model.input_min(i) + 0.7 * t.model.input_max(i));
    xd(i) = x[i];
  }
  ASSERT_EQ(net.forward(x, q), hal::Status::kOk);
  const Eigen::VectorXd want = predictGraspMapOpenCv(t, xd);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(q[j], want(j), 1e-5);
  EXPECT_THROW(predictGraspMap(t.model, Eigen::VectorXd::Zero(9)), Error);  // 9 inputs for a 10-input network
}

TEST(GraspMapNetwork, ModelFileRoundTripsAndAnotherHandsModelIsRefused) {
  const GraspMapNetwork& m = trained("barrett").model;
  const std::string path = testing::TempDir() + "/barrett_map.pb";
  writeProtoFile(path, m);
  const GraspMapNetwork back = loadGraspMapNetwork(path, "barrett");
  EXPECT_EQ(back.SerializeAsString(), m.SerializeAsString());
  try {
    loadGraspMapNetwork(path, "dlr");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(path), std::string::npos) << w;
    EXPECT_NE(w.find("barrett hand, not of the dlr hand"), std::string::npos) << w;
  }
  std::remove(path.c_str());
}

TEST(GraspMapNetwork, ValidationNamesWhatIsWrong) {
  const GraspMapNetwork good = trained("barrett").model;
  auto expectRefused = [&](GraspMapNetwork m, const std::string& needle) {
    try {
      validateGraspMapNetwork(m, "m.pb");
      ADD_FAILURE() << "accepted; wanted an error with " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("m.pb: ", 0), 0u) << e.what();
    }
  };
  EXPECT_NO_THROW(validateGraspMapNetwork(good, "m.pb"));
  GraspMapNetwork m = good;
  m.set_hand("shadow");
  expectRefused(m, "unknown robot hand 'shadow'");
  m = good;
  m.mutable_hidden_weights()->RemoveLast();
  expectRefused(m, "hidden_weights has");
  m = good;
  m.set_output_weights(0, std::nan(""));
  expectRefused(m, "not finite");
  m = good;
  m.set_joints(0, "thumb_roll");
  expectRefused(m, "joint 0 is 'thumb_roll'");
  m = good;
  m.set_input_max(2, m.input_min(2));
  expectRefused(m, "min < max");
  m = good;
  m.set_hidden(33);
  expectRefused(m, "hidden must be in [1, 32]");
}

TEST(GraspMapNetwork, BadTrainingOptionsAreErrors) {
  const HumanToRobotCorrespondence c(barrettHand(), cli::mappingHumanReference());
  const GraspMapPairs pairs = makeGraspMapPairs(c, cli::mappingPostures(1, true, 5, 0), false);
  GraspMapTrainOptions o;
  o.hidden = 33;  // more than the firmware holds
  EXPECT_THROW(trainGraspMap(c.hand(), pairs, o), Error);
  o = {};
  o.method = "adam";
  EXPECT_THROW(trainGraspMap(c.hand(), pairs, o), Error);
  EXPECT_THROW(trainGraspMap(dlrHand(), pairs, {}), Error);  // 3 joint columns for the 12 of the DLR hand
}

// The board's eq. 4.1 against the host's, on emulated glove samples (with tracker noise and a
// turning wrist), and mapGlove() as gloveInputs() then forward().
TEST(GraspMapFirmware, GloveInputsAreTheHostsEquation41) {
  const auto recs = cli::emulatedRecordings(3, {"medium_wrap", "precision_disc"}, 0, 2);
  fw::GraspMapNet net;
  ASSERT_EQ(net.load(test::firmwareParams(trained("dlr").model)), hal::Status::kOk);
  int frames = 0;
  for (const auto& rec : recs)
    for (const auto& f : rec.frames()) {
      hal::GloveReading r{};
      for (int k = 0; k < 4; ++k) {
        const auto& s = f.sensors(k);
        r.sensor[k] = {{s.x_m(), s.y_m(), s.z_m()}, {s.qw(), s.qx(), s.qy(), s.qz()}};
      }
      float in[9];
      ASSERT_EQ(fw::gloveInputs(r, in), hal::Status::kOk);
      const auto want = fingertipFeatures(f);
      for (int i = 0; i < 9; ++i) EXPECT_NEAR(in[i], want(i), 1e-6) << i;
      float a[fw::GraspMapNetParams::kMaxJoints], b[fw::GraspMapNetParams::kMaxJoints];
      ASSERT_EQ(net.mapGlove(r, 0.0f, a), hal::Status::kOk);
      ASSERT_EQ(net.forward(in, b), hal::Status::kOk);
      for (int j = 0; j < net.joints(); ++j) EXPECT_EQ(a[j], b[j]);
      ++frames;
    }
  EXPECT_GT(frames, 60);
  hal::GloveReading bad{};
  bad.sensor[0].quaternion[0] = 0.5;  // not a unit quaternion
  float in[9] = {7};
  EXPECT_EQ(fw::gloveInputs(bad, in), hal::Status::kInvalid);
  EXPECT_EQ(in[0], 7);
}

TEST(GraspMapFirmware, RefusesBadNetworksAndKeepsThePreviousOne) {
  const fw::GraspMapNetParams good = test::firmwareParams(trained("barrett").model);
  fw::GraspMapNet net;
  float x[9] = {}, q[fw::GraspMapNetParams::kMaxJoints] = {};
  EXPECT_EQ(net.forward(x, q), hal::Status::kNoData);  // no network yet
  ASSERT_EQ(net.load(good), hal::Status::kOk);
  fw::GraspMapNetParams bad = good;
  bad.hidden = fw::GraspMapNetParams::kMaxHidden + 1;
  EXPECT_EQ(net.load(bad), hal::Status::kInvalid);
  bad = good;
  bad.hidden = 0;
  EXPECT_EQ(net.load(bad), hal::Status::kInvalid);
  bad = good;
  bad.hidden_weights[3] = std::nanf("");
  EXPECT_EQ(net.load(bad), hal::Status::kInvalid);
  bad = good;
  bad.joint_max_rad[0] = bad.joint_min_rad[0];
  EXPECT_EQ(net.load(bad), hal::Status::kInvalid);
  bad = good;
  bad.alpha = 0;
  EXPECT_EQ(net.load(bad), hal::Status::kInvalid);
  EXPECT_EQ(net.params().hidden, good.hidden);  // the good one kept
  for (int i = 0; i < 9; ++i) x[i] = 0.5f * (good.input_min[i] + good.input_max[i]);
  EXPECT_EQ(net.forward(x, q), hal::Status::kOk);
  q[0] = 123.0f;
  x[4] = std::nanf("");
  EXPECT_EQ(net.forward(x, q), hal::Status::kInvalid);
  EXPECT_EQ(q[0], 123.0f);  // joints untouched
}

TEST(GraspMapFirmware, JointsStayInsideTheirRangesForInputsOutsideTraining) {
  const fw::GraspMapNetParams p = test::firmwareParams(trained("robonaut").model);
  fw::GraspMapNet net;
  ASSERT_EQ(net.load(p), hal::Status::kOk);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int k = 0; k < 500; ++k) {
    float x[9], q[fw::GraspMapNetParams::kMaxJoints];
    for (float& v : x) v = u(rng);  // up to a metre away: far outside the hand
    ASSERT_EQ(net.forward(x, q), hal::Status::kOk);
    for (int j = 0; j < p.joints; ++j) {
      EXPECT_GE(q[j], p.joint_min_rad[j]);
      EXPECT_LE(q[j], p.joint_max_rad[j]);
    }
  }
}

}  // namespace
}  // namespace apprentice::grasp
