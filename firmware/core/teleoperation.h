// Teleoperation from the data glove (thesis 2.5): the back-of-hand sensor's motion, through a
// hand filter (teleop.filter: the Kalman filter of hand_kalman.h, or the alpha-beta tracker of
// hand_tracker.h), is the operator's desired tool velocity; the virtual fixture (eqs. 2.1-2.7)
// observes the filtered hand and shapes that velocity; every control tick turns it into a
// joint reference by IK, held inside the workspace and slowed near singularities.
#pragma once
#include <stdint.h>

#include <Eigen/Geometry>

#include "firmware/core/arm_io.h"
#include "firmware/core/command_result.h"
#include "firmware/core/hand_kalman.h"
#include "firmware/core/hand_tracker.h"
#include "firmware/core/params.h"
#include "firmware/core/virtual_fixture.h"
#include "hal/glove.h"
#include "proto/link.npb.h"

namespace apprentice::fw {

class Teleoperation {
 public:
  /// The fixture is the firmware's one VirtualFixture (model upload loads it).
  Teleoperation(const ArmModel& model, const ArmIo& arm, const ParamTable& params, VirtualFixture& fixture)
      : model_(model), arm_(arm), params_(params), fixture_(fixture) {}

  /// Checks a Teleop{enable} command and starts from the tool pose at the joint reference
  /// q_ref (the caller checked that the arm may move and is idle).
  CommandResult start(const apprentice_link_Teleop& t, const Vector6d& q_ref);
  /// Every glove sample: the hand filter's update and, while teleoperating, the desired
  /// velocity and the fixture's observation.
  void onGlove(const hal::GloveReading& g, bool teleoperating);
  /// One control tick at firmware time now_us from the joint reference q_ref: the next
  /// reference (q_next, qd_next). Out of reach it holds (q_next = q_ref, zero speed).
  void step(uint64_t now_us, const Vector6d& q_ref, Vector6d& q_next, Vector6d& qd_next);

 private:
  /// The fixture's observation of the hand position h: a dead-zone step, or with
  /// fixture.per_sample the step so far (VirtualFixture::preview).
  void observeHand(const Eigen::Vector3d& h);

  const ArmModel& model_;
  const ArmIo& arm_;
  const ParamTable& params_;
  VirtualFixture& fixture_;
  bool use_fixture_ = false;
  double scale_ = 1.0, max_speed_m_s_ = 0.3;
  Eigen::Isometry3d ref_ = Eigen::Isometry3d::Identity();  // the tool reference
  HandTracker hand_tracker_;
  HandKalman hand_kalman_;
  Eigen::Vector3d hand_stored_m_ = Eigen::Vector3d::Zero();  // the dead zone's stored sample
  uint64_t hand_prev_us_ = 0;  // the filter's last sample
  bool filter_valid_ = false;  // the filter has a sample
  bool hand_valid_ = false;    // teleoperation has its first (stored) sample
  Eigen::Vector3d v_user_ = Eigen::Vector3d::Zero();  // the operator's velocity (m/s)
  uint64_t v_user_us_ = 0;
};

}  // namespace apprentice::fw
