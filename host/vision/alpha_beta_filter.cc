#include "host/vision/alpha_beta_filter.h"

#include <cmath>

#include "common/error.h"

namespace apprentice::vision {
namespace {
double wrapRad(double a) noexcept {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}
}  // namespace

AlphaBetaFilter::AlphaBetaFilter(double alpha, double beta, double dt_s) : alpha_(alpha), beta_(beta), dt_(dt_s) {
  if (!(alpha > 0 && alpha <= 1)) throw Error("alpha-beta filter: alpha must be in (0, 1]");
  if (!(beta > 0 && beta < 4 - 2 * alpha)) throw Error("alpha-beta filter: beta must be in (0, 4 - 2 alpha)");
  if (!(dt_s > 0)) throw Error("alpha-beta filter: dt_s must be > 0");
}

void AlphaBetaFilter::reset(const Pose& z) noexcept {
  x_.setZero();
  x_.head<6>() = z;
  init_ = true;
}

const AlphaBetaFilter::State& AlphaBetaFilter::predict() noexcept {
  // F = [I dT I; 0 I] (eq. 3.8): constant velocity between frames.
  x_.head<6>() += dt_ * x_.tail<6>();
  for (int i = 3; i < 6; ++i) x_[i] = wrapRad(x_[i]);
  return x_;
}

const AlphaBetaFilter::State& AlphaBetaFilter::update(const Pose& z) noexcept {
  if (!init_) {
    reset(z);
    return x_;
  }
  predict();
  Pose r = z - x_.head<6>();  // innovation z - H x_{k+1|k}
  for (int i = 3; i < 6; ++i) r[i] = wrapRad(r[i]);
  x_.head<6>() += alpha_ * r;
  x_.tail<6>() += (beta_ / dt_) * r;
  for (int i = 3; i < 6; ++i) x_[i] = wrapRad(x_[i]);
  return x_;
}

}  // namespace apprentice::vision
