#include "host/grasp/neural_grasp_map.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "common/error.h"
#include "common/files.h"

namespace apprentice::grasp {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// The firmware's sizes (firmware/core/grasp_map_net.h): a model the board cannot hold is refused
// here already.
constexpr int kMaxInputs = 10, kMaxHidden = 32, kMaxJoints = 16;

const char* const kInputNames[10] = {"thumb_x_m", "thumb_y_m", "thumb_z_m", "index_x_m", "index_y_m",
                                     "index_z_m", "little_x_m", "little_y_m", "little_z_m", "object_size_m"};

// A finger's own frame: x along the open finger (base to open fingertip), z the normal of the
// plane it curls in (base, open and closed fingertip), y = z x x.
Eigen::Matrix3d fingerFrame(const Eigen::Vector3d& base, const Eigen::Vector3d& open, const Eigen::Vector3d& closed,
                            const std::string& what) {
  const Eigen::Vector3d a = open - base, b = closed - base;
  const Eigen::Vector3d n = a.cross(b);
  if (a.norm() < 1e-6 || b.norm() < 1e-6 || n.norm() < 1e-6 * a.norm() * b.norm())
    throw Error(what + ": base, open and closed fingertip are on a line; no finger frame");
  Eigen::Matrix3d m;
  m.col(0) = a.normalized();
  m.col(2) = n.normalized();
  m.col(1) = m.col(2).cross(m.col(0));
  return m;
}

// f(s) = beta (1 - exp(-alpha s)) / (1 + exp(-alpha s)), as OpenCV's SIGMOID_SYM computes it.
double sigmoid(double s, double alpha, double beta) {
  const double e = std::exp(-alpha * s);
  if (!std::isfinite(e)) return -beta;
  return beta * (1.0 - e) / (1.0 + e);
}

double scaleInput(double x, double lo, double hi) { return 2.0 * (x - lo) / (hi - lo) - 1.0; }

Eigen::VectorXd unscaleJoints(const GraspMapNetwork& m, const Eigen::VectorXd& y) {
  Eigen::VectorXd q(y.size());
  for (int j = 0; j < y.size(); ++j) {
    const double lo = m.joint_min_rad(j), hi = m.joint_max_rad(j);
    q(j) = std::clamp(lo + (y(j) + 1.0) * 0.5 * (hi - lo), lo, hi);
  }
  return q;
}

void checkInputs(const GraspMapNetwork& m, const Eigen::VectorXd& x) {
  if (x.size() != m.inputs_size())
    throw Error("grasp map network of the " + m.hand() + " hand takes " + std::to_string(m.inputs_size()) +
                " inputs, got " + std::to_string(x.size()));
}

}  // namespace

std::vector<FingerAssignment> fingerAssignments(const std::string& hand) {
  if (hand == "barrett") return {{kGloveThumb, "f3"}, {kGloveIndex, "f1"}, {kGloveLittle, "f2"}};
  if (hand == "dlr")
    return {{kGloveThumb, "thumb"}, {kGloveIndex, "index"}, {kGloveLittle, "middle"}, {kGloveLittle, "ring"}};
  if (hand == "robonaut")
    return {{kGloveThumb, "thumb"},   {kGloveIndex, "index"},   {kGloveLittle, "middle"},
            {kGloveLittle, "ring"}, {kGloveLittle, "little"}};
  throw Error("unknown robot hand '" + hand + "' (known: barrett, dlr, robonaut)");
}

HumanToRobotCorrespondence::HumanToRobotCorrespondence(RobotHandModel hand, const HumanHandReference& human)
    : hand_(std::move(hand)) {
  static const char* const glove_names[3] = {"thumb", "index", "little"};
  const Eigen::VectorXd open = hand_.openPosture(), closed = hand_.closedPosture();
  for (const FingerAssignment& a : fingerAssignments(hand_.name)) {
    Map m;
    m.glove_finger = a.glove_finger;
    m.robot_finger = hand_.finger(a.robot_finger);
    const HumanFingerReference& h = human[static_cast<size_t>(a.glove_finger)];
    const Eigen::Matrix3d hf = fingerFrame(h.base_m, h.open_tip_m, h.closed_tip_m,
                                           std::string("human ") + glove_names[a.glove_finger] + " finger");
    const Eigen::Vector3d rbase = hand_.linkPoints(m.robot_finger, open).front();
    const Eigen::Vector3d ropen = hand_.fingertip(m.robot_finger, open);
    const Eigen::Matrix3d rf = fingerFrame(rbase, ropen, hand_.fingertip(m.robot_finger, closed),
                                           hand_.name + " finger " + a.robot_finger);
    // Scaled by the robot finger's reach over the human one's: the open fingertips coincide.
    const double scale = (ropen - rbase).norm() / (h.open_tip_m - h.base_m).norm();
    m.human_base = h.base_m;
    m.robot_base = rbase;
    m.linear = scale * rf * hf.transpose();
    // The closed fingertip's direction in the human frame, for the starting guess.
    m.human_closed = hf.transpose() * (h.closed_tip_m - h.base_m);
    m.human_open = hf.transpose() * (h.open_tip_m - h.base_m);
    m.human_frame = hf;
    maps_.push_back(m);
  }
}

std::vector<FingertipTarget> HumanToRobotCorrespondence::targets(const GloveFingertips& tips) const {
  std::vector<FingertipTarget> t;
  for (const Map& m : maps_)
    t.push_back({m.robot_finger, m.robot_base + m.linear * (tips[m.glove_finger] - m.human_base)});
  return t;
}

Eigen::VectorXd HumanToRobotCorrespondence::fittedJoints(const GloveFingertips& tips) const {
  // Start from the posture as closed as each finger looks.
  const Eigen::VectorXd open = hand_.openPosture(), closed = hand_.closedPosture();
  Eigen::VectorXd share_sum = Eigen::VectorXd::Zero(hand_.dofCount()), count = share_sum;
  for (const Map& m : maps_) {
    // How far the fingertip has turned from the open towards the closed direction, about the
    // base in the finger's plane.
    const Eigen::Vector3d w = m.human_frame.transpose() * (tips[m.glove_finger] - m.human_base);
    const auto angle = [](const Eigen::Vector3d& v) { return std::atan2(-v.y(), v.x()); };
    const double closed_angle = angle(m.human_closed) - angle(m.human_open);
    const double share = std::abs(closed_angle) > 1e-6
                             ? std::clamp((angle(w) - angle(m.human_open)) / closed_angle, 0.0, 1.0) : 0.0;
    const RobotFinger& f = hand_.fingers[static_cast<size_t>(m.robot_finger)];
    std::vector<int> used;
    if (f.turn_dof >= 0) used.push_back(f.turn_dof);
    for (const FingerLink& l : f.links)
      if (l.dof >= 0) used.push_back(l.dof);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    for (int d : used) {
      share_sum(d) += share;
      count(d) += 1;
    }
  }
  Eigen::VectorXd start = open;
  for (int d = 0; d < hand_.dofCount(); ++d)
    if (count(d) > 0) start(d) = open(d) + share_sum(d) / count(d) * (closed(d) - open(d));
  return fitFingertips(hand_, targets(tips), start);
}

Eigen::VectorXd graspMapInputs(const GraspMapSample& s, bool object_size) {
  Eigen::VectorXd x(object_size ? 10 : 9);
  x << s.tips.thumb_m, s.tips.index_m, s.tips.little_m, Eigen::VectorXd::Constant(object_size ? 1 : 0, s.object_size_m);
  return x;
}

GraspMapPairs makeGraspMapPairs(const HumanToRobotCorrespondence& c, const std::vector<GraspMapSample>& samples,
                                bool object_size) {
  const std::vector<int> mapped = c.hand().mappedDofs();
  GraspMapPairs p;
  p.inputs.resize(static_cast<int>(samples.size()), object_size ? 10 : 9);
  p.joints_rad.resize(static_cast<int>(samples.size()), static_cast<int>(mapped.size()));
  for (size_t i = 0; i < samples.size(); ++i) {
    const int r = static_cast<int>(i);
    p.inputs.row(r) = graspMapInputs(samples[i], object_size).transpose();
    const Eigen::VectorXd q = c.fittedJoints(samples[i].tips);
    for (size_t j = 0; j < mapped.size(); ++j) p.joints_rad(r, static_cast<int>(j)) = q(mapped[j]);
  }
  return p;
}

int thesisHiddenNeurons(const std::string& hand) {
  if (hand == "barrett") return 4;
  if (hand == "dlr") return 11;
  if (hand == "robonaut") return 12;
  throw Error("unknown robot hand '" + hand + "' (known: barrett, dlr, robonaut)");
}

int defaultHiddenNeurons(const std::string& hand) {
  if (hand == "barrett") return 16;
  if (hand == "dlr" || hand == "robonaut") return 24;
  throw Error("unknown robot hand '" + hand + "' (known: barrett, dlr, robonaut)");
}

double thesisRmsDeg(const std::string& hand) {
  if (hand == "barrett") return 1.47;
  if (hand == "dlr") return 1.15;
  if (hand == "robonaut") return 1.11;
  throw Error("unknown robot hand '" + hand + "' (known: barrett, dlr, robonaut)");
}

TrainedGraspMap trainGraspMap(const RobotHandModel& hand, const GraspMapPairs& pairs, const GraspMapTrainOptions& o) {
  const std::vector<int> mapped = hand.mappedDofs();
  const int n = static_cast<int>(pairs.inputs.rows()), n_in = static_cast<int>(pairs.inputs.cols());
  const int n_out = static_cast<int>(mapped.size());
  const int hidden = o.hidden > 0 ? o.hidden : defaultHiddenNeurons(hand.name);
  if (n < 2) throw Error("grasp map training needs at least 2 pairs, got " + std::to_string(n));
  if (n_in != 9 && n_in != 10) throw Error("grasp map inputs must be 9 or 10 columns, got " + std::to_string(n_in));
  if (pairs.joints_rad.rows() != n || pairs.joints_rad.cols() != n_out)
    throw Error("grasp map pairs: " + std::to_string(pairs.joints_rad.cols()) + " joint columns for the " +
                std::to_string(n_out) + " mapped joints of the " + hand.name + " hand");
  if (o.hidden < 0 || hidden < 2 || hidden > kMaxHidden)
    throw Error("--hidden must be in [2, " + std::to_string(kMaxHidden) + "], got " + std::to_string(o.hidden));
  if (o.method != "rprop" && o.method != "backprop")
    throw Error("training method must be rprop or backprop, got '" + o.method + "'");
  if (o.max_iterations < 1) throw Error("--iterations must be >= 1, got " + std::to_string(o.max_iterations));

  GraspMapNetwork m;
  m.set_hand(hand.name);
  for (int i = 0; i < n_in; ++i) m.add_inputs(kInputNames[i]);
  m.set_object_size_input(n_in == 10);
  for (int d : mapped) {
    const HandDof& dof = hand.dofs[static_cast<size_t>(d)];
    m.add_joints(dof.name);
    m.add_joint_min_rad(dof.mapping_min_rad);
    m.add_joint_max_rad(dof.mapping_max_rad);
  }
  m.set_hidden(static_cast<uint32_t>(hidden));
  // Inputs to [-1, 1] by their training range (a constant input gets a unit range around it).
  for (int i = 0; i < n_in; ++i) {
    double lo = pairs.inputs.col(i).minCoeff(), hi = pairs.inputs.col(i).maxCoeff();
    if (hi - lo < 1e-9) {
      lo -= 0.5;
      hi += 0.5;
    }
    m.add_input_min(lo);
    m.add_input_max(hi);
  }
  cv::Mat x(n, n_in, CV_32F), y(n, n_out, CV_32F);  // TrainData takes floats
  for (int r = 0; r < n; ++r) {
    for (int i = 0; i < n_in; ++i) x.at<float>(r, i) = (float)scaleInput(pairs.inputs(r, i), m.input_min(i), m.input_max(i));
    for (int j = 0; j < n_out; ++j)
      y.at<float>(r, j) = (float)std::clamp(scaleInput(pairs.joints_rad(r, j), m.joint_min_rad(j), m.joint_max_rad(j)), -1.0, 1.0);
  }

  TrainedGraspMap t;
  t.ann = cv::ml::ANN_MLP::create();
  t.ann->setLayerSizes(cv::Mat(std::vector<int>{n_in, hidden, n_out}));
  t.ann->setActivationFunction(cv::ml::ANN_MLP::SIGMOID_SYM, 0, 0);  // alpha 2/3, beta 1.7159
  if (o.method == "rprop")
    t.ann->setTrainMethod(cv::ml::ANN_MLP::RPROP, 0.1, FLT_EPSILON);
  else
    t.ann->setTrainMethod(cv::ml::ANN_MLP::BACKPROP, 0.1, 0.1);
  t.ann->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, o.max_iterations, o.epsilon));
  bool ok = false;
  try {
    ok = t.ann->train(cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y),
                      cv::ml::ANN_MLP::NO_INPUT_SCALE | cv::ml::ANN_MLP::NO_OUTPUT_SCALE);
  } catch (const cv::Exception& e) {
    throw Error(std::string("grasp map training failed: ") + e.what());
  }
  if (!ok) throw Error("grasp map training failed (OpenCV ANN_MLP::train returned false)");

  // Our own scaling replaces OpenCV's: its input and output scales must be the identity.
  const cv::Mat in_scale = t.ann->getWeights(0), out_scale = t.ann->getWeights(3);
  for (int i = 0; i < in_scale.cols; ++i)
    if (in_scale.at<double>(0, i) != (i % 2 == 0 ? 1.0 : 0.0)) throw Error("OpenCV scaled the grasp map inputs");
  for (int i = 0; i < out_scale.cols; ++i)
    if (out_scale.at<double>(0, i) != (i % 2 == 0 ? 1.0 : 0.0)) throw Error("OpenCV scaled the grasp map outputs");
  const cv::Mat w1 = t.ann->getWeights(1), w2 = t.ann->getWeights(2);
  for (int r = 0; r < w1.rows; ++r)
    for (int c = 0; c < w1.cols; ++c) m.add_hidden_weights(w1.at<double>(r, c));
  for (int r = 0; r < w2.rows; ++r)
    for (int c = 0; c < w2.cols; ++c) m.add_output_weights(w2.at<double>(r, c));
  m.set_alpha(2.0 / 3.0);
  m.set_beta(1.7159);
  GraspMapTraining* tr = m.mutable_training();
  tr->set_samples(static_cast<uint32_t>(n));
  tr->set_method(o.method);
  tr->set_max_iterations(static_cast<uint32_t>(o.max_iterations));
  t.model = m;
  validateGraspMapNetwork(t.model, "trained grasp map network");
  t.model.mutable_training()->set_train_rms_deg(graspMapError(t.model, pairs).rms_deg);
  return t;
}

Eigen::VectorXd predictGraspMap(const GraspMapNetwork& m, const Eigen::VectorXd& in) {
  checkInputs(m, in);
  const int n_in = m.inputs_size(), h = static_cast<int>(m.hidden()), n_out = m.joints_size();
  Eigen::VectorXd x(n_in), hid(h), y(n_out);
  for (int i = 0; i < n_in; ++i) x(i) = scaleInput(in(i), m.input_min(i), m.input_max(i));
  for (int k = 0; k < h; ++k) {
    double s = m.hidden_weights(n_in * h + k);
    for (int i = 0; i < n_in; ++i) s += x(i) * m.hidden_weights(i * h + k);
    hid(k) = sigmoid(s, m.alpha(), m.beta());
  }
  for (int j = 0; j < n_out; ++j) {
    double s = m.output_weights(h * n_out + j);
    for (int k = 0; k < h; ++k) s += hid(k) * m.output_weights(k * n_out + j);
    y(j) = sigmoid(s, m.alpha(), m.beta());
  }
  return unscaleJoints(m, y);
}

Eigen::VectorXd predictGraspMapOpenCv(const TrainedGraspMap& t, const Eigen::VectorXd& in) {
  checkInputs(t.model, in);
  cv::Mat x(1, static_cast<int>(in.size()), CV_64F), y;
  for (int i = 0; i < in.size(); ++i) x.at<double>(0, i) = scaleInput(in(i), t.model.input_min(i), t.model.input_max(i));
  t.ann->predict(x, y);
  Eigen::VectorXd out(y.cols);
  for (int j = 0; j < y.cols; ++j) out(j) = y.at<double>(0, j);
  return unscaleJoints(t.model, out);
}

GraspMapError graspMapError(const GraspMapNetwork& m, const GraspMapPairs& p) {
  if (p.inputs.cols() != m.inputs_size() || p.joints_rad.cols() != m.joints_size())
    throw Error("grasp map pairs do not fit the network (" + std::to_string(p.inputs.cols()) + " inputs, " +
                std::to_string(p.joints_rad.cols()) + " joints for " + std::to_string(m.inputs_size()) + " and " +
                std::to_string(m.joints_size()) + ")");
  GraspMapError e;
  const int n = static_cast<int>(p.inputs.rows()), j = static_cast<int>(p.joints_rad.cols());
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(j);
  for (int r = 0; r < n; ++r) {
    const Eigen::VectorXd d = predictGraspMap(m, p.inputs.row(r).transpose()) - p.joints_rad.row(r).transpose();
    sq += d.cwiseProduct(d);
  }
  if (n == 0) return e;
  e.rms_deg = std::sqrt(sq.sum() / (static_cast<double>(n) * j)) * kRadToDeg;
  for (int k = 0; k < j; ++k) e.per_joint_rms_deg.push_back(std::sqrt(sq(k) / n) * kRadToDeg);
  return e;
}

void validateGraspMapNetwork(const GraspMapNetwork& m, const std::string& where) {
  auto fail = [&](const std::string& what) { throw Error(where + ": " + what); };
  const auto& names = robotHandNames();
  if (std::find(names.begin(), names.end(), m.hand()) == names.end())
    fail("unknown robot hand '" + m.hand() + "' (known: barrett, dlr, robonaut)");
  const RobotHandModel hand = robotHand(m.hand());
  const int n_in = m.inputs_size(), h = static_cast<int>(m.hidden()), n_out = m.joints_size();
  if (n_in != (m.object_size_input() ? 10 : 9))
    fail(std::to_string(n_in) + " inputs; a network takes 9 (10 with the object size)");
  for (int i = 0; i < n_in; ++i)
    if (m.inputs(i) != kInputNames[i]) fail("input " + std::to_string(i) + " is '" + m.inputs(i) + "', not " + kInputNames[i]);
  const std::vector<int> mapped = hand.mappedDofs();
  if (n_out != static_cast<int>(mapped.size()))
    fail(std::to_string(n_out) + " joints; the " + m.hand() + " hand's mapping drives " + std::to_string(mapped.size()));
  for (int j = 0; j < n_out; ++j)
    if (m.joints(j) != hand.dofs[static_cast<size_t>(mapped[static_cast<size_t>(j)])].name)
      fail("joint " + std::to_string(j) + " is '" + m.joints(j) + "', not " +
           hand.dofs[static_cast<size_t>(mapped[static_cast<size_t>(j)])].name);
  if (h < 1 || h > kMaxHidden) fail("hidden must be in [1, " + std::to_string(kMaxHidden) + "], got " + std::to_string(h));
  if (n_in > kMaxInputs || n_out > kMaxJoints) fail("larger than the firmware's network");
  if (m.input_min_size() != n_in || m.input_max_size() != n_in) fail("input_min and input_max need one value per input");
  for (int i = 0; i < n_in; ++i)
    if (!std::isfinite(m.input_min(i)) || !std::isfinite(m.input_max(i)) || !(m.input_min(i) < m.input_max(i)))
      fail("input " + m.inputs(i) + ": range must be finite with min < max");
  if (m.joint_min_rad_size() != n_out || m.joint_max_rad_size() != n_out)
    fail("joint_min_rad and joint_max_rad need one value per joint");
  for (int j = 0; j < n_out; ++j)
    if (!std::isfinite(m.joint_min_rad(j)) || !std::isfinite(m.joint_max_rad(j)) || !(m.joint_min_rad(j) < m.joint_max_rad(j)))
      fail("joint " + m.joints(j) + ": range must be finite with min < max");
  if (m.hidden_weights_size() != (n_in + 1) * h)
    fail("hidden_weights has " + std::to_string(m.hidden_weights_size()) + " values, not (inputs + 1) x hidden = " +
         std::to_string((n_in + 1) * h));
  if (m.output_weights_size() != (h + 1) * n_out)
    fail("output_weights has " + std::to_string(m.output_weights_size()) + " values, not (hidden + 1) x joints = " +
         std::to_string((h + 1) * n_out));
  for (double w : m.hidden_weights())
    if (!std::isfinite(w)) fail("hidden_weights holds a value that is not finite");
  for (double w : m.output_weights())
    if (!std::isfinite(w)) fail("output_weights holds a value that is not finite");
  if (!(m.alpha() > 0) || !std::isfinite(m.alpha()) || !(m.beta() > 0) || !std::isfinite(m.beta()))
    fail("alpha and beta must be finite and > 0");
}

GraspMapNetwork loadGraspMapNetwork(const std::string& path, const std::string& expected_hand) {
  GraspMapNetwork m;
  readProtoFile(path, m);
  validateGraspMapNetwork(m, path);
  if (!expected_hand.empty() && m.hand() != expected_hand)
    throw Error(path + ": a grasp map network of the " + m.hand() + " hand, not of the " + expected_hand + " hand");
  return m;
}

}  // namespace apprentice::grasp
