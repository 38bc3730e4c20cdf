#include "sim/robot/sim_hal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "common/error.h"

namespace apprentice::sim {

// ---- arm and gripper -----------------------------------------------------------------------

hal::Status SimArm::read(hal::JointState& out) {
  world_.jointPositions(out.position_rad);
  world_.jointVelocities(out.velocity_rad_s);
  return hal::Status::kOk;
}

hal::Status SimArm::writeTorques(const double torque_nm[hal::kArmJoints]) {
  for (int i = 0; i < hal::kArmJoints; ++i)
    if (!std::isfinite(torque_nm[i])) return hal::Status::kInvalid;
  world_.setJointTorques(torque_nm);
  return hal::Status::kOk;
}

hal::Status SimArm::limits(int joint, hal::JointLimits& out) const {
  if (joint < 0 || joint >= hal::kArmJoints) return hal::Status::kInvalid;
  out.position_min_rad = -ur5::kPositionMax_rad[joint];
  out.position_max_rad = ur5::kPositionMax_rad[joint];
  out.velocity_max_rad_s = ur5::kVelocityMax_rad_s;
  out.torque_max_nm = ur5::kTorqueMax_nm[joint];
  return hal::Status::kOk;
}

hal::Status SimGripper::read(hal::GripperReading& out) {
  out.width_m = world_.gripperWidth_m();
  out.velocity_m_s = world_.gripperVelocity_m_s();
  out.force_n = world_.gripperSqueezeForce_n();
  out.current_a = 0.0;  // the simulated actuator has no current sensor
  return hal::Status::kOk;
}

hal::Status SimGripper::writeForce(double force_n) {
  if (!std::isfinite(force_n)) return hal::Status::kInvalid;
  world_.setGripperForce(force_n);
  return hal::Status::kOk;
}

hal::Status SimGripper::limits(hal::GripperLimits& out) const {
  out.width_min_m = ur5::kWidthMin_m;
  out.width_max_m = ur5::kWidthMax_m;
  out.force_max_n = ur5::kGripForceMax_n;
  return hal::Status::kOk;
}

// ---- hand motion and glove -----------------------------------------------------------------
namespace {

void normalize(double q[4]) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) q[i] /= n;
}

// Spherical linear interpolation of unit quaternions (w, x, y, z), shortest arc.
void slerp(const double a[4], const double b_in[4], double t, double out[4]) {
  double b[4] = {b_in[0], b_in[1], b_in[2], b_in[3]};
  double c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (c < 0) {
    for (double& v : b) v = -v;
    c = -c;
  }
  double wa = 1 - t, wb = t;
  if (c < 0.9995) {
    const double th = std::acos(c), s = std::sin(th);
    wa = std::sin((1 - t) * th) / s;
    wb = std::sin(t * th) / s;
  }
  for (int i = 0; i < 4; ++i) out[i] = wa * a[i] + wb * b[i];
  normalize(out);
}

// Rotates v by unit quaternion q (w, x, y, z).
void rotate(const double q[4], const double v[3], double out[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  for (int r = 0; r < 3; ++r) out[r] = R[r][0] * v[0] + R[r][1] * v[1] + R[r][2] * v[2];
}

}  // namespace

KeyframeHandMotion::KeyframeHandMotion(std::vector<HandKeyframe> frames)
    : frames_(std::move(frames)) {
  if (frames_.empty()) throw Error("hand motion: no keyframes");
  for (size_t i = 0; i < frames_.size(); ++i) {
    HandKeyframe& f = frames_[i];
    const std::string where = "hand motion: keyframe " + std::to_string(i);
    if (!std::isfinite(f.time_s) || f.time_s < 0) throw Error(where + ": time_s must be >= 0");
    if (i > 0 && !(f.time_s > frames_[i - 1].time_s))
      throw Error(where + ": time_s " + std::to_string(f.time_s) +
                  " is not after the previous keyframe's");
    for (int s = 0; s < hal::kGloveSensors; ++s) {
      hal::SensorPose& p = f.sensor[s];
      double n2 = 0;
      bool finite = true;
      for (double v : p.position_m) finite = finite && std::isfinite(v);
      for (double v : p.quaternion) {
        finite = finite && std::isfinite(v);
        n2 += v * v;
      }
      if (!finite) throw Error(where + ": sensor " + std::to_string(s) + " pose is not finite");
      if (std::abs(std::sqrt(n2) - 1.0) > 1e-3)
        throw Error(where + ": sensor " + std::to_string(s) + " quaternion is not unit");
      normalize(p.quaternion);
    }
  }
}

bool KeyframeHandMotion::poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) {
  const auto after = std::upper_bound(frames_.begin(), frames_.end(), t_s,
                                      [](double t, const HandKeyframe& f) { return t < f.time_s; });
  if (after == frames_.begin() || after == frames_.end()) {
    const HandKeyframe& f = after == frames_.begin() ? frames_.front() : frames_.back();
    std::copy(f.sensor, f.sensor + hal::kGloveSensors, out);
    return after != frames_.end() || t_s <= frames_.back().time_s;
  }
  const HandKeyframe& a = *(after - 1);
  const HandKeyframe& b = *after;
  const double u = (t_s - a.time_s) / (b.time_s - a.time_s);
  for (int s = 0; s < hal::kGloveSensors; ++s) {
    for (int k = 0; k < 3; ++k)
      out[s].position_m[k] = (1 - u) * a.sensor[s].position_m[k] + u * b.sensor[s].position_m[k];
    slerp(a.sensor[s].quaternion, b.sensor[s].quaternion, u, out[s].quaternion);
  }
  return true;
}

bool BuiltInHandMotion::poseAt(double t, hal::SensorPose out[hal::kGloveSensors]) {
  constexpr double kPi = 3.14159265358979323846;
  // Back of the hand: a slow figure-eight 25 cm above the table in front of the robot.
  const double back[3] = {-0.45 + 0.10 * std::sin(2 * kPi * t / 8.0),
                          -0.05 + 0.12 * std::sin(4 * kPi * t / 8.0),
                          0.25 + 0.03 * std::sin(2 * kPi * t / 4.0)};
  // Palm down (hand z along the base -z), turning gently about the vertical.
  const double yaw = 0.3 * std::sin(2 * kPi * t / 8.0);
  double q[4] = {0.0, std::cos(yaw / 2), std::sin(yaw / 2), 0.0};  // Rz(yaw) * Rx(pi)
  normalize(q);
  // Fingertip offsets in the hand frame, closed and open; the grip opens with g in [0, 1].
  const double g = 0.5 + 0.5 * std::sin(2 * kPi * t / 4.0);
  const double closed[3][3] = {{0.06, 0.03, 0.05}, {0.09, 0.0, 0.06}, {0.07, -0.05, 0.06}};
  const double open[3][3] = {{0.05, 0.09, 0.02}, {0.17, 0.02, 0.01}, {0.14, -0.07, 0.01}};
  for (int k = 0; k < 3; ++k) out[0].position_m[k] = back[k];
  std::copy(q, q + 4, out[0].quaternion);
  for (int f = 0; f < 3; ++f) {
    double local[3], world[3];
    for (int k = 0; k < 3; ++k) local[k] = closed[f][k] + g * (open[f][k] - closed[f][k]);
    rotate(q, local, world);
    for (int k = 0; k < 3; ++k) out[f + 1].position_m[k] = back[k] + world[k];
    std::copy(q, q + 4, out[f + 1].quaternion);
  }
  return true;
}

SimGlove::SimGlove(const hal::Clock& clock, uint64_t seed, double noise_m) : clock_(clock), rng_(seed) {
  setNoise(noise_m);
  start_us_ = clock_.micros();
}

void SimGlove::setNoise(double noise_m) {
  if (!std::isfinite(noise_m) || noise_m < 0)
    throw Error("glove: noise_m must be >= 0 (got " + std::to_string(noise_m) + ")");
  noise_m_ = noise_m;
}

void SimGlove::load(std::unique_ptr<HandMotionSource> source) {
  source_ = std::move(source);
  start_us_ = clock_.micros();
  last_read_us_ = start_us_;
  next_sample_ = 0;
}

hal::Status SimGlove::read(hal::GloveReading& out) {
  const uint64_t now = clock_.micros();
  if (now < start_us_ || now < last_read_us_) {  // the clock went back: start over
    start_us_ = now;
    next_sample_ = 0;
  }
  last_read_us_ = now;
  // Sample k is taken at start + k / 30 s.
  const uint64_t k = static_cast<uint64_t>((now - start_us_) * hal::kGloveRateHz / 1e6);
  if (k < next_sample_) return hal::Status::kNoData;
  next_sample_ = k + 1;
  const uint64_t t_us = start_us_ + static_cast<uint64_t>(std::llround(k * 1e6 / hal::kGloveRateHz));
  const double t_s = static_cast<double>(t_us - start_us_) * 1e-6;
  hal::SensorPose truth[hal::kGloveSensors];
  HandMotionSource& src = source_ ? *source_ : builtin_;
  if (src.poseAt(t_s, truth)) std::copy(truth, truth + hal::kGloveSensors, last_);
  out.time_us = t_us;
  for (int s = 0; s < hal::kGloveSensors; ++s) {
    out.sensor[s] = last_[s];
    for (double& p : out.sensor[s].position_m) p += noise_m_ * noise_(rng_);
  }
  return hal::Status::kOk;
}

// ---- non-volatile store --------------------------------------------------------------------

SimNvStore::SimNvStore(const std::string& path, size_t size, size_t sector_size)
    : path_(path), sector_size_(sector_size) {
  if (size == 0 || sector_size == 0 || size % sector_size != 0)
    throw Error("nv store " + path + ": size " + std::to_string(size) +
                " must be a positive multiple of the sector size " + std::to_string(sector_size));
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("nv store " + path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    ::close(fd_);
    throw Error("nv store " + path + ": cannot stat: " + std::strerror(errno));
  }
  bytes_.assign(size, 0xFF);
  if (st.st_size == 0) {
    if (flush(0, size) != hal::Status::kOk) {
      ::close(fd_);
      throw Error("nv store " + path + ": cannot initialize: " + std::strerror(errno));
    }
  } else if (static_cast<size_t>(st.st_size) != size) {
    ::close(fd_);
    throw Error("nv store " + path + ": file has " + std::to_string(st.st_size) +
                " bytes, expected " + std::to_string(size));
  } else if (::pread(fd_, bytes_.data(), size, 0) != static_cast<ssize_t>(size)) {
    ::close(fd_);
    throw Error("nv store " + path + ": cannot read: " + std::strerror(errno));
  }
}

SimNvStore::~SimNvStore() {
  if (fd_ >= 0) ::close(fd_);
}

hal::Status SimNvStore::flush(size_t offset, size_t n) {
  size_t done = 0;
  while (done < n) {
    const ssize_t w = ::pwrite(fd_, bytes_.data() + offset + done, n - done,
                               static_cast<off_t>(offset + done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return hal::Status::kError;
    done += static_cast<size_t>(w);
  }
  return ::fdatasync(fd_) == 0 ? hal::Status::kOk : hal::Status::kError;
}

hal::Status SimNvStore::read(size_t offset, uint8_t* buf, size_t n) {
  if (offset > bytes_.size() || n > bytes_.size() - offset || (n > 0 && !buf))
    return hal::Status::kInvalid;
  std::copy(bytes_.begin() + offset, bytes_.begin() + offset + n, buf);
  return hal::Status::kOk;
}

hal::Status SimNvStore::eraseSector(size_t offset) {
  if (offset >= bytes_.size()) return hal::Status::kInvalid;
  const size_t start = offset / sector_size_ * sector_size_;
  std::fill(bytes_.begin() + start, bytes_.begin() + start + sector_size_, 0xFF);
  return flush(start, sector_size_);
}

hal::Status SimNvStore::write(size_t offset, const uint8_t* buf, size_t n) {
  if (offset > bytes_.size() || n > bytes_.size() - offset || (n > 0 && !buf))
    return hal::Status::kInvalid;
  size_t todo = n;
  const bool cut = cut_after_ >= 0;
  if (cut) {
    todo = std::min(n, static_cast<size_t>(cut_after_));
    cut_after_ = -1;
  }
  for (size_t i = 0; i < todo; ++i) bytes_[offset + i] &= buf[i];  // flash clears bits only
  const hal::Status st = flush(offset, todo);
  if (cut) return hal::Status::kError;
  return st;
}

// ---- board -----------------------------------------------------------------------------------

SimBoard::SimBoard(SimWorld& world, const SimBoardOptions& o)
    : world_(world),
      clock_(world),
      arm_(world),
      gripper_(world),
      glove_(o.glove_clock ? *o.glove_clock : clock_, o.glove_seed, o.glove_noise_m),
      store_(o.nv_store_path, o.nv_store_size, o.nv_sector_size) {}

hal::Hal SimBoard::hal(hal::ByteLink& link) {
  return hal::Hal{clock_, arm_, gripper_, glove_, link, store_, kBoardName};
}

}  // namespace apprentice::sim
