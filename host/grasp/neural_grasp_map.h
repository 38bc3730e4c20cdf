// Grasp mapping by an artificial neural network (thesis 4.1.2-4.1.4): the glove's three
// fingertip sensors (9 inputs, or 10 with the object size) map to a robot hand's joints through
// a two-layer network of sigmoid neurons trained by back-propagation (OpenCV ml's ANN_MLP).
//
// Training pairs are made as in the thesis, with a least-squares fit in place of the person who
// drags the robot hand in GraspIt! into the pose that corresponds to theirs: each human finger
// controls one or more robot fingers (4.1.3: the Barrett hand's three fingers; the DLR hand's
// thumb, index, and middle + ring under the little finger; the Robonaut's thumb, index, and
// middle + ring + little under the little finger). A human fingertip is carried into the robot
// finger's frame by the similarity that puts the human finger's base on the robot finger's,
// turns the human finger's frame (along the open finger, normal to the plane it curls in) onto
// the robot finger's and scales by the robot finger's reach over the human one's, so that the
// open fingertips coincide; the robot's joints are then fitted to those scaled fingertips inside
// the mapping ranges (whose spread limits prevent finger lock, figs. 4.7, 4.8). Inputs and
// joints are scaled to [-1, 1].
#pragma once
#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/ml.hpp>

#include "host/grasp/robot_hand_kinematics.h"
#include "proto/grasp_map.pb.h"

namespace apprentice::grasp {

/// The glove's fingertip sensors relative to the back-of-hand sensor, in its frame (eq. 4.1), m.
struct GloveFingertips {
  Eigen::Vector3d thumb_m = Eigen::Vector3d::Zero(), index_m = Eigen::Vector3d::Zero(),
                  little_m = Eigen::Vector3d::Zero();
  const Eigen::Vector3d& operator[](int finger) const { return finger == 0 ? thumb_m : finger == 1 ? index_m : little_m; }
};

/// The glove's fingers, in input order.
enum GloveFinger : int { kGloveThumb = 0, kGloveIndex = 1, kGloveLittle = 2 };

/// Where a human finger starts and where its fingertip sensor is when open and when closed,
/// in the back-of-hand sensor's frame (m): the human side of the finger correspondence.
struct HumanFingerReference {
  Eigen::Vector3d base_m = Eigen::Vector3d::Zero(), open_tip_m = Eigen::Vector3d::Zero(),
                  closed_tip_m = Eigen::Vector3d::Zero();
};
/// The reference of each glove finger (thumb, index, little).
using HumanHandReference = std::array<HumanFingerReference, 3>;

/// A human finger and a robot finger it controls.
struct FingerAssignment {
  int glove_finger = 0;
  std::string robot_finger;
};
/// The thesis's assignment for a hand (4.1.3). Throws Error for an unknown hand.
std::vector<FingerAssignment> fingerAssignments(const std::string& hand);

/// The human-to-robot fingertip correspondence of one hand and the fit of its joints.
class HumanToRobotCorrespondence {
 public:
  /// Throws Error if a reference is degenerate (base, open and closed tips on a line).
  HumanToRobotCorrespondence(RobotHandModel hand, const HumanHandReference& human);
  const RobotHandModel& hand() const { return hand_; }
  /// The robot fingertip targets for a glove reading.
  std::vector<FingertipTarget> targets(const GloveFingertips& tips) const;
  /// The robot joints (all dofCount(), fixed ones at their value) fitted to targets(tips).
  Eigen::VectorXd fittedJoints(const GloveFingertips& tips) const;

 private:
  struct Map {
    int glove_finger = 0, robot_finger = 0;
    Eigen::Vector3d human_base, robot_base;
    Eigen::Matrix3d linear;       // scaled rotation from the human finger's frame to the robot's
    Eigen::Matrix3d human_frame;  // columns: the human finger's x, y, z in the glove's frame
    Eigen::Vector3d human_open, human_closed;  // fingertips in the human finger's frame
  };
  RobotHandModel hand_;
  std::vector<Map> maps_;
};

/// One human posture as the glove sees it, with the object it holds (size 0: none).
struct GraspMapSample {
  GloveFingertips tips;
  double object_size_m = 0;
};

/// Training or test pairs: one row per sample.
struct GraspMapPairs {
  Eigen::MatrixXd inputs;      ///< 9 columns, 10 with the object size
  Eigen::MatrixXd joints_rad;  ///< one column per mapped joint (RobotHandModel::mappedDofs())
};

/// The network's inputs for a sample: 9 coordinates (m), then the object size if asked.
Eigen::VectorXd graspMapInputs(const GraspMapSample& sample, bool object_size);

/// Pairs of inputs and fitted joint values (the mapped dofs) for samples.
GraspMapPairs makeGraspMapPairs(const HumanToRobotCorrespondence& correspondence,
                                const std::vector<GraspMapSample>& samples, bool object_size);

/// The thesis's hidden-layer size for a hand (4.1.3: 4, 11 and 12 hidden neurons).
int thesisHiddenNeurons(const std::string& hand);
/// The hidden-layer size the project trains with by default: 16, 24 and 24, chosen like the
/// thesis's by the RMS error, on the validation users 501-505 (docs/grasp_mapping_net.md).
int defaultHiddenNeurons(const std::string& hand);
/// The thesis's RMS joint error for a hand (degrees: 1.47, 1.15, 1.11).
double thesisRmsDeg(const std::string& hand);

struct GraspMapTrainOptions {
  int hidden = 0;                 ///< hidden neurons; 0: defaultHiddenNeurons(hand)
  std::string method = "rprop";   ///< "rprop" (resilient back-propagation) or "backprop"
  int max_iterations = 20000;     ///< epochs
  double epsilon = 1e-12;         ///< stop when the error changes less than this
};

/// A trained network and the OpenCV model it came from.
struct TrainedGraspMap {
  GraspMapNetwork model;
  cv::Ptr<cv::ml::ANN_MLP> ann;
};

/// Trains the network on pairs for a hand (inputs scaled by their ranges in pairs, joints by
/// their mapping ranges). Throws Error for empty pairs, a bad option or a failed training.
TrainedGraspMap trainGraspMap(const RobotHandModel& hand, const GraspMapPairs& pairs, const GraspMapTrainOptions& options);

/// The network's joint values (mapped dofs, clamped to their ranges) for one input row,
/// computed in double precision from the model's weights.
Eigen::VectorXd predictGraspMap(const GraspMapNetwork& model, const Eigen::VectorXd& inputs);

/// The network's outputs in [-1, 1] units (before unscaling and clamping) from the OpenCV model,
/// unscaled and clamped like predictGraspMap: what OpenCV's predict gives for the model.
Eigen::VectorXd predictGraspMapOpenCv(const TrainedGraspMap& trained, const Eigen::VectorXd& inputs);

/// RMS of the joint errors (degrees) of the model on pairs: over every joint of every pair, and
/// per joint.
struct GraspMapError {
  double rms_deg = 0;
  std::vector<double> per_joint_rms_deg;
};
GraspMapError graspMapError(const GraspMapNetwork& model, const GraspMapPairs& pairs);

/// Throws Error, prefixed by where, unless the model is whole and consistent: a known hand,
/// 9 or 10 inputs, the hand's mapped joints as outputs, weights of the right sizes, finite
/// values, ranges with min < max.
void validateGraspMapNetwork(const GraspMapNetwork& model, const std::string& where);

/// Reads a model file and validates it; with expected_hand non-empty, a model of another hand
/// is an Error naming both.
GraspMapNetwork loadGraspMapNetwork(const std::string& path, const std::string& expected_hand);

}  // namespace apprentice::grasp
