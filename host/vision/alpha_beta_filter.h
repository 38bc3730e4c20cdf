// Pose tracking over frames (thesis 3.6.1.1): the 12-state constant-velocity model of eqs.
// 3.6-3.8 with the alpha-beta filter of eq. 3.9, the measured pose used as measurement.
#pragma once
#include <Eigen/Core>

namespace apprentice::vision {

class AlphaBetaFilter {
 public:
  /// Measured pose z = [X, Y, Z (m), roll, pitch, yaw (rad)].
  using Pose = Eigen::Matrix<double, 6, 1>;
  /// State x = [pose, its rates (m/s, rad/s)], eq. 3.6.
  using State = Eigen::Matrix<double, 12, 1>;

  /// Gains W = [alpha I; beta / dT I]. Throws Error unless 0 < alpha <= 1,
  /// 0 < beta < 4 - 2 alpha (the stable region) and dt_s > 0.
  AlphaBetaFilter(double alpha, double beta, double dt_s);

  /// Starts at pose z with zero velocity.
  void reset(const Pose& z) noexcept;
  /// x_{k+1|k} = F x_k (eq. 3.8); returns the predicted state (the filter keeps it).
  const State& predict() noexcept;
  /// predict(), then x_{k+1|k+1} = x_{k+1|k} + W (z - H x_{k+1|k}) (eq. 3.9). Angle residuals
  /// are wrapped to (-pi, pi].
  const State& update(const Pose& z) noexcept;
  /// H x: the pose part of the state.
  Pose pose() const noexcept { return x_.head<6>(); }
  const State& state() const noexcept { return x_; }
  bool initialized() const noexcept { return init_; }

 private:
  double alpha_, beta_, dt_;
  State x_ = State::Zero();
  bool init_ = false;
};

}  // namespace apprentice::vision
