// The simulated board: HAL devices backed by a SimWorld (clock, arm, gripper), a glove that
// plays back human hand motion, and a flash-like non-volatile store in a file. The firmware
// runs on these exactly as it would on a board (DESIGN.md: ArduPilot SITL shape).
#pragma once
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "hal/hal.h"
#include "sim/robot/sim_world.h"

namespace apprentice::sim {

/// Firmware time = simulated time of the world (advanced by SimWorld::step()).
class SimClock final : public hal::Clock {
 public:
  explicit SimClock(const SimWorld& world) : world_(world) {}
  uint64_t micros() const override { return world_.time_us(); }

 private:
  const SimWorld& world_;
};

/// The arm's drives: encoders read from the world, torques written into it.
class SimArm final : public hal::Arm {
 public:
  explicit SimArm(SimWorld& world) : world_(world) {}
  hal::Status read(hal::JointState& out) override;
  /// kInvalid (and nothing applied) if any torque is not finite; saturated otherwise.
  hal::Status writeTorques(const double torque_nm[hal::kArmJoints]) override;
  hal::Status limits(int joint, hal::JointLimits& out) const override;

 private:
  SimWorld& world_;
};

/// The parallel-jaw gripper's actuator and sensors.
class SimGripper final : public hal::Gripper {
 public:
  explicit SimGripper(SimWorld& world) : world_(world) {}
  hal::Status read(hal::GripperReading& out) override;
  /// kInvalid if not finite; saturated at +-100 N otherwise.
  hal::Status writeForce(double force_n) override;
  hal::Status limits(hal::GripperLimits& out) const override;

 private:
  SimWorld& world_;
};

/// Poses of the four glove sensors at one instant of a human hand motion.
struct HandKeyframe {
  double time_s;  ///< since the start of the motion
  hal::SensorPose sensor[hal::kGloveSensors];
};

/// Where a SimGlove gets the human hand's motion from (the emulated person, a recording).
class HandMotionSource {
 public:
  virtual ~HandMotionSource() = default;
  /// Writes the true sensor poses at time t_s since the motion started (noise-free); returns
  /// false when the motion is over (then the glove holds its last pose).
  virtual bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) = 0;
};

/// A recorded motion: timestamped keyframes, linearly interpolated (positions) and slerped
/// (orientations) between them.
class KeyframeHandMotion final : public HandMotionSource {
 public:
  /// Throws apprentice::Error if empty, times are not strictly increasing from >= 0, or a
  /// pose is not finite or its quaternion not of unit norm (tolerance 1e-3).
  explicit KeyframeHandMotion(std::vector<HandKeyframe> frames);
  bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) override;
  double duration_s() const { return frames_.back().time_s; }

 private:
  std::vector<HandKeyframe> frames_;
};

/// The built-in motion played when nothing is loaded: a relaxed hand, palm down, sweeping
/// slowly over the table in front of the robot (period 8 s) while the fingers open and close
/// (period 4 s); it never ends.
class BuiltInHandMotion final : public HandMotionSource {
 public:
  bool poseAt(double t_s, hal::SensorPose out[hal::kGloveSensors]) override;
};

/// The data glove (thesis 4.1.1): samples the hand motion at 30 Hz of simulated time and adds
/// seeded Gaussian position noise (default 1.5 cm per axis, as the magnetic trackers' 1-2 cm).
class SimGlove final : public hal::Glove {
 public:
  /// Throws apprentice::Error if noise_m is negative or not finite.
  SimGlove(const hal::Clock& clock, uint64_t seed = 1, double noise_m = 0.015);
  /// Plays `source` from the current time on; nullptr returns to the built-in motion.
  void load(std::unique_ptr<HandMotionSource> source);
  /// The sensor's white position noise std per axis from the next sample on. Throws
  /// apprentice::Error if negative or not finite.
  void setNoise(double noise_m);
  double noise_m() const { return noise_m_; }
  /// The true (noise-free) pose of sensor s at the last sample taken; a new hand motion can
  /// start from it so the glove does not jump.
  const hal::SensorPose& lastTruePose(int s) const { return last_[s]; }
  /// The newest sample when a 30 Hz sample instant has passed since the last read; kNoData
  /// otherwise. Samples missed between reads are skipped (the tracker keeps no queue).
  hal::Status read(hal::GloveReading& out) override;

 private:
  const hal::Clock& clock_;
  std::unique_ptr<HandMotionSource> source_;
  BuiltInHandMotion builtin_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  double noise_m_ = 0.0;
  uint64_t start_us_ = 0;
  uint64_t last_read_us_ = 0;
  uint64_t next_sample_ = 0;  // index of the next 30 Hz sample instant since start_us_
  hal::SensorPose last_[hal::kGloveSensors]{};
};

/// NOR-flash-like store in a file: erase sets a sector to 0xFF, programming can only clear
/// bits (1 -> 0), every operation is written through to the file (pwrite + fdatasync).
class SimNvStore final : public hal::NvStore {
 public:
  /// Opens or creates `path` (a new file is fully erased). Throws apprentice::Error if the
  /// file cannot be opened or has another size, or size is not a multiple of sector_size.
  SimNvStore(const std::string& path, size_t size = 64 * 1024, size_t sector_size = 4096);
  ~SimNvStore() override;
  SimNvStore(const SimNvStore&) = delete;
  SimNvStore& operator=(const SimNvStore&) = delete;

  size_t size() const override { return bytes_.size(); }
  size_t sectorSize() const override { return sector_size_; }
  hal::Status read(size_t offset, uint8_t* buf, size_t n) override;
  hal::Status eraseSector(size_t offset) override;
  /// Programs bytes (stored = old AND new, as flash does). kInvalid out of range.
  hal::Status write(size_t offset, const uint8_t* buf, size_t n) override;

  /// Fault injection: the next write stores only its first `bytes` bytes and returns kError,
  /// as a power cut would leave it. Erases are not affected.
  void cutPowerAfter(size_t bytes) { cut_after_ = static_cast<long long>(bytes); }

 private:
  hal::Status flush(size_t offset, size_t n);
  std::string path_;
  size_t sector_size_;
  std::vector<uint8_t> bytes_;
  int fd_ = -1;
  long long cut_after_ = -1;
};

/// Everything a firmware needs from the simulated board, built on one SimWorld.
struct SimBoardOptions {
  std::string nv_store_path = "apprentice-sim-nv.bin";
  size_t nv_store_size = 64 * 1024;
  size_t nv_sector_size = 4096;
  uint64_t glove_seed = 1;
  double glove_noise_m = 0.015;
  /// The clock the glove stamps its samples with; nullptr means the world's (SimClock). A
  /// firmware whose clock is not the world's (apprentice-firmware's monotonic clock across
  /// scene loads) must give its own, or glove samples look stale to it.
  const hal::Clock* glove_clock = nullptr;
};

class SimBoard {
 public:
  static constexpr const char* kBoardName = "sim-ur5";
  SimBoard(SimWorld& world, const SimBoardOptions& options = {});
  /// The HAL the firmware runs on; `link` is the transport (sim/link) and must outlive it.
  hal::Hal hal(hal::ByteLink& link);

  SimWorld& world() { return world_; }
  SimClock& clock() { return clock_; }
  SimArm& arm() { return arm_; }
  SimGripper& gripper() { return gripper_; }
  SimGlove& glove() { return glove_; }
  SimNvStore& store() { return store_; }

 private:
  SimWorld& world_;
  SimClock clock_;
  SimArm arm_;
  SimGripper gripper_;
  SimGlove glove_;
  SimNvStore store_;
};

}  // namespace apprentice::sim
