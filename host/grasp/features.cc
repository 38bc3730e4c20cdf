#include "host/grasp/features.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace apprentice::grasp {

Eigen::Matrix3d handRotationFromEuler(double phi, double psi, double gamma) {
  const double cf = std::cos(phi), sf = std::sin(phi), cp = std::cos(psi), sp = std::sin(psi),
               cg = std::cos(gamma), sg = std::sin(gamma);
  Eigen::Matrix3d m;  // eq. 4.2
  m << cf * cp, sf * cp, -sp,
      -sf * cg + cf * sp * sg, cf * cg + sf * sp * sg, cp * sg,
      sf * sg + cf * sp * cg, -cf * sg + sf * sp * cg, cp * cg;
  return m;
}

Eigen::Vector3d eulerAngles(const Eigen::Matrix3d& r) {
  const double psi = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  return {std::atan2(r(1, 0), r(0, 0)), psi, std::atan2(r(2, 1), r(2, 2))};
}

Eigen::Matrix3d sensorRotation(const link::Pose& s) {
  Eigen::Quaterniond q(s.qw(), s.qx(), s.qy(), s.qz());
  q.normalize();
  return q.toRotationMatrix();
}

namespace {
Eigen::Vector3d position(const link::Pose& s) { return {s.x_m(), s.y_m(), s.z_m()}; }
void requireSensors(const link::GloveSample& f) {
  if (f.sensors_size() != 4)
    throw Error("glove frame has " + std::to_string(f.sensors_size()) + " sensors, expected 4");
}
}  // namespace

Eigen::Matrix<double, kPostureDim, 1> fingertipFeatures(const link::GloveSample& frame) {
  requireSensors(frame);
  const Eigen::Matrix3d m = sensorRotation(frame.sensors(0)).transpose();  // M of eq. 4.2
  const Eigen::Vector3d xr = position(frame.sensors(0));
  Eigen::Matrix<double, kPostureDim, 1> p;
  for (int k = 0; k < 3; ++k) p.segment<3>(3 * k) = m * (position(frame.sensors(k + 1)) - xr);
  return p;
}

Eigen::MatrixXd fingertipFeatureSequence(const GloveRecording& rec) {
  Eigen::MatrixXd out(rec.frames_size(), kPostureDim);
  for (int t = 0; t < rec.frames_size(); ++t) out.row(t) = fingertipFeatures(rec.frames(t)).transpose();
  return out;
}

Eigen::VectorXd sampleClock(const GloveRecording& rec) {
  if (!(rec.rate_hz() > 0) || !std::isfinite(rec.rate_hz()))
    throw Error("recording rate_hz must be > 0");
  const int n = rec.frames_size();
  const double period_us = 1e6 / rec.rate_hz();
  Eigen::VectorXd clock(n);
  for (int t = 0; t < n; ++t) {
    if (t == 0) {
      clock(0) = 0;
      continue;
    }
    const uint64_t a = rec.frames(t - 1).time_us(), b = rec.frames(t).time_us();
    if (b <= a)
      throw Error("glove frame " + std::to_string(t) + ": time_us " + std::to_string(b) +
                  " does not increase");
    const double dt_us = static_cast<double>(b - a);
    const double periods = std::round(dt_us / period_us);
    clock(t) = clock(t - 1) +
               (periods >= 1 && std::abs(dt_us - periods * period_us) <= 1.0 ? periods
                                                                              : dt_us / period_us);
  }
  return clock;
}

Eigen::MatrixXd evenFingertipFeatureSequence(const GloveRecording& rec) {
  const Eigen::MatrixXd f = fingertipFeatureSequence(rec);
  if (f.rows() < 2) return f;
  const Eigen::VectorXd clock = sampleClock(rec);
  const int k = std::max(2, static_cast<int>(std::lround(clock(clock.size() - 1))) + 1);
  return resample(f, clock, k);
}

Eigen::MatrixXd armStateTrajectory(const GloveRecording& rec) {
  const int n = rec.frames_size();
  if (n == 0) throw Error("arm trajectory of an empty recording");
  if (!(rec.rate_hz() > 0)) throw Error("recording rate_hz must be > 0");
  for (const auto& f : rec.frames()) requireSensors(f);
  // 4.3.5.1: everything relative to the final hand pose.
  const Eigen::Matrix3d rf = sensorRotation(rec.frames(n - 1).sensors(0));
  const Eigen::Vector3d pf = position(rec.frames(n - 1).sensors(0));
  Eigen::MatrixXd s(n, kArmStateDim);
  for (int t = 0; t < n; ++t) {
    const link::Pose& b = rec.frames(t).sensors(0);
    s.block<1, 3>(t, 0) = (rf.transpose() * (position(b) - pf)).transpose();
    Eigen::Vector3d e = eulerAngles(rf.transpose() * sensorRotation(b));
    if (t > 0)  // unwrap so a turn through +-pi stays continuous
      for (int a = 0; a < 3; ++a) {
        const double prev = s(t - 1, 3 + a);
        e(a) += 2 * M_PI * std::round((prev - e(a)) / (2 * M_PI));
      }
    s.block<1, 3>(t, 3) = e.transpose();
  }
  // Unwrapping was anchored at the first frame; re-anchor at the final pose (angles 0 there).
  for (int a = 0; a < 3; ++a) {
    const double offset = 2 * M_PI * std::round(s(n - 1, 3 + a) / (2 * M_PI));
    s.col(3 + a).array() -= offset;
  }
  const double rate = rec.rate_hz();
  const Eigen::VectorXd clock = sampleClock(rec);  // in periods of 1 / rate
  for (int t = 0; t < n; ++t) {
    const int a = std::max(0, t - 1), b = std::min(n - 1, t + 1);
    if (a == b)
      s.block<1, 6>(t, 6).setZero();
    else
      s.block<1, 6>(t, 6) = (s.block<1, 6>(b, 0) - s.block<1, 6>(a, 0)) * rate / (clock(b) - clock(a));
  }
  return s;
}

Eigen::MatrixXd resample(const Eigen::MatrixXd& x, int k) {
  if (k < 2) throw Error("resampling needs k >= 2, got " + std::to_string(k));
  if (x.rows() == 0) throw Error("resampling an empty trajectory");
  Eigen::MatrixXd out(k, x.cols());
  const double last = static_cast<double>(x.rows() - 1);
  for (int i = 0; i < k; ++i) {
    const double u = last * i / (k - 1);
    const int a = static_cast<int>(std::floor(u));
    const int b = std::min(a + 1, static_cast<int>(x.rows() - 1));
    const double w = u - a;
    out.row(i) = (1 - w) * x.row(a) + w * x.row(b);
  }
  return out;
}

Eigen::MatrixXd resample(const Eigen::MatrixXd& x, const Eigen::VectorXd& times, int k) {
  if (k < 2) throw Error("resampling needs k >= 2, got " + std::to_string(k));
  if (x.rows() == 0) throw Error("resampling an empty trajectory");
  if (times.size() != x.rows())
    throw Error("resampling " + std::to_string(x.rows()) + " rows with " +
                std::to_string(times.size()) + " time stamps");
  for (Eigen::Index t = 1; t < times.size(); ++t)
    if (!(times(t) > times(t - 1)))
      throw Error("resampling by time: time of row " + std::to_string(t) + " does not increase");
  Eigen::MatrixXd out(k, x.cols());
  if (x.rows() == 1) {
    for (int i = 0; i < k; ++i) out.row(i) = x.row(0);
    return out;
  }
  const Eigen::Index last = x.rows() - 1;
  const double span = times(last) - times(0);
  Eigen::Index a = 0;
  for (int i = 0; i < k; ++i) {
    const double u = times(0) + span * i / (k - 1);
    while (a + 1 < last && times(a + 1) <= u) ++a;  // times(a) <= u < times(a + 1)
    const double w = std::clamp((u - times(a)) / (times(a + 1) - times(a)), 0.0, 1.0);
    out.row(i) = (1 - w) * x.row(a) + w * x.row(a + 1);
  }
  return out;
}

std::vector<std::complex<double>> dftComponents(const Eigen::VectorXd& x, int fc) {
  const Eigen::Index n = x.size();
  if (n == 0) throw Error("DFT of an empty signal");
  if (fc < 1 || fc >= n)
    throw Error("DFT cut-off f_c = " + std::to_string(fc) + " must be in 1.." +
                std::to_string(n - 1));
  std::vector<std::complex<double>> out;
  for (int mu = 1; mu <= fc; ++mu) {
    std::complex<double> sum = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      sum += x(i) * std::polar(1.0, -2.0 * M_PI * mu * static_cast<double>(i) / n);
    out.push_back(sum / static_cast<double>(n));  // eq. 4.5
  }
  return out;
}

double dftDistance(const Eigen::VectorXd& x, const Eigen::VectorXd& y, int fc) {
  if (x.size() != y.size())
    throw Error("DFT distance of signals of length " + std::to_string(x.size()) + " and " +
                std::to_string(y.size()));
  const auto a = dftComponents(x, fc), b = dftComponents(y, fc);
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d += std::norm(a[i] - b[i]);  // eq. 4.6
  return d;
}

double euclideanDistance(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  if (x.size() != y.size()) throw Error("Euclidean distance of signals of unequal length");
  return (x - y).norm();  // eq. 4.4
}

}  // namespace apprentice::grasp
