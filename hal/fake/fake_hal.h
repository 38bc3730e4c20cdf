// A fake backend for unit tests: every device is plain memory a test can read and set, and the
// arm and gripper have simple decoupled dynamics so closed-loop code can be exercised.
#pragma once
#include <string.h>

#include "hal/hal.h"

namespace apprentice::hal::fake {

class FakeClock final : public Clock {
 public:
  uint64_t micros() const override { return now_us; }
  uint64_t now_us = 0;
};

/// Reproducible "random" bytes (xorshift64*, seeded), or a failing source for tests.
class FakeRandom final : public Random {
 public:
  bool fill(uint8_t* buf, size_t n) override {
    if (fail) return false;
    for (size_t i = 0; i < n; ++i) {
      state ^= state >> 12;
      state ^= state << 25;
      state ^= state >> 27;
      buf[i] = uint8_t((state * 0x2545F4914F6CDD1Dull) >> 56);
    }
    return true;
  }
  uint64_t state = 0x9E3779B97F4A7C15ull;
  bool fail = false;
};

/// Each joint is an inertia with viscous damping driven by the commanded torque plus a
/// test-set disturbance torque: J qdd = tau + disturbance - b qd.
class FakeArm final : public Arm {
 public:
  FakeArm() {
    for (int i = 0; i < kArmJoints; ++i) {
      lim[i] = {-3.0, 3.0, 3.0, 150.0};
      inertia_kg_m2[i] = 0.5;
    }
  }
  Status read(JointState& out) override {
    if (fail_reads) return Status::kError;
    out = state;
    return Status::kOk;
  }
  Status writeTorques(const double torque_nm[kArmJoints]) override {
    memcpy(torque, torque_nm, sizeof(torque));
    ++writes;
    return Status::kOk;
  }
  Status limits(int joint, JointLimits& out) const override {
    if (joint < 0 || joint >= kArmJoints) return Status::kInvalid;
    out = lim[joint];
    return Status::kOk;
  }
  /// Advances the dynamics by dt_s (semi-implicit Euler).
  void step(double dt_s) {
    for (int i = 0; i < kArmJoints; ++i) {
      double qdd = (torque[i] + disturbance_nm[i] - damping * state.velocity_rad_s[i]) /
                   inertia_kg_m2[i];
      state.velocity_rad_s[i] += qdd * dt_s;
      state.position_rad[i] += state.velocity_rad_s[i] * dt_s;
    }
  }
  JointState state{};
  double torque[kArmJoints]{};
  double disturbance_nm[kArmJoints]{};
  double inertia_kg_m2[kArmJoints];
  double damping = 0.5;
  JointLimits lim[kArmJoints];
  bool fail_reads = false;
  int writes = 0;
};

/// Jaws as a mass on a slide; an object of object_width_m (0 = none) stops them with a stiff
/// spring, whose compression gives the measured force.
class FakeGripper final : public Gripper {
 public:
  Status read(GripperReading& out) override {
    out = reading;
    return Status::kOk;
  }
  Status writeForce(double force_n) override {
    command_n = force_n;
    return Status::kOk;
  }
  Status limits(GripperLimits& out) const override {
    out = {0.0, 0.085, 100.0};
    return Status::kOk;
  }
  void step(double dt_s) {
    double contact = 0.0;
    if (object_width_m > 0.0 && reading.width_m < object_width_m)
      contact = 20000.0 * (object_width_m - reading.width_m);
    double f = command_n + contact - 40.0 * reading.velocity_m_s;
    reading.velocity_m_s += f / 0.5 * dt_s;
    reading.width_m += reading.velocity_m_s * dt_s;
    if (reading.width_m < 0.0) { reading.width_m = 0.0; reading.velocity_m_s = 0.0; }
    if (reading.width_m > 0.085) { reading.width_m = 0.085; reading.velocity_m_s = 0.0; }
    reading.force_n = contact;
  }
  GripperReading reading{0.085, 0.0, 0.0, 0.0};
  double command_n = 0.0;
  double object_width_m = 0.0;
};

class FakeGlove final : public Glove {
 public:
  Status read(GloveReading& out) override {
    if (!fresh) return Status::kNoData;
    fresh = false;
    out = sample;
    return Status::kOk;
  }
  void push(const GloveReading& r) { sample = r; fresh = true; }
  GloveReading sample{};
  bool fresh = false;
};

/// Two byte queues: what the host sent (to_fw) and what the firmware wrote (from_fw).
template <size_t kCapacity = 1 << 16>
class FakeByteLinkT final : public ByteLink {
 public:
  size_t read(uint8_t* buf, size_t max) override {
    size_t n = 0;
    while (n < max && in_head != in_tail) buf[n++] = to_fw[in_head++ % kCapacity];
    return n;
  }
  size_t writable() const override { return kCapacity - (out_tail - out_head); }
  size_t write(const uint8_t* buf, size_t n) override {
    size_t k = 0;
    while (k < n && writable() > 0) from_fw[out_tail++ % kCapacity] = buf[k++];
    return k;
  }
  /// Test side: queue bytes for the firmware.
  void inject(const uint8_t* buf, size_t n) {
    for (size_t i = 0; i < n; ++i) to_fw[in_tail++ % kCapacity] = buf[i];
  }
  /// Test side: take everything the firmware wrote.
  size_t drain(uint8_t* buf, size_t max) {
    size_t n = 0;
    while (n < max && out_head != out_tail) buf[n++] = from_fw[out_head++ % kCapacity];
    return n;
  }
  uint8_t to_fw[kCapacity];
  uint8_t from_fw[kCapacity];
  size_t in_head = 0, in_tail = 0, out_head = 0, out_tail = 0;
};
using FakeByteLink = FakeByteLinkT<>;

/// RAM-backed flash with sector erase. cut_after_bytes >= 0 simulates a power cut: writes
/// stop taking effect once that many more bytes have been programmed.
template <size_t kBytes = 256 * 1024, size_t kSector = 4096>
class FakeNvStoreT final : public NvStore {
 public:
  FakeNvStoreT() { memset(mem, 0xFF, sizeof(mem)); }
  size_t size() const override { return kBytes; }
  size_t sectorSize() const override { return kSector; }
  Status read(size_t offset, uint8_t* buf, size_t n) override {
    if (offset + n > kBytes) return Status::kInvalid;
    memcpy(buf, mem + offset, n);
    return Status::kOk;
  }
  Status eraseSector(size_t offset) override {
    if (offset >= kBytes) return Status::kInvalid;
    if (powered_off()) return Status::kError;
    size_t base = offset / kSector * kSector;
    memset(mem + base, 0xFF, kSector);
    return Status::kOk;
  }
  Status write(size_t offset, const uint8_t* buf, size_t n) override {
    if (offset + n > kBytes) return Status::kInvalid;
    for (size_t i = 0; i < n; ++i) {
      if (cut_after_bytes == 0) cut_after_bytes = -2;
      if (powered_off()) return Status::kError;
      mem[offset + i] &= buf[i];  // flash programs 1 -> 0 only
      if (cut_after_bytes > 0) --cut_after_bytes;
    }
    return Status::kOk;
  }
  bool powered_off() const { return cut_after_bytes == -2; }
  uint8_t mem[kBytes];
  long cut_after_bytes = -1;  ///< -1: never; n >= 0: cut after n more bytes; -2: cut
};
using FakeNvStore = FakeNvStoreT<>;

/// A whole fake board, ready to hand to the firmware as a hal::Hal.
struct FakeBoard {
  FakeClock clock;
  FakeArm arm;
  FakeGripper gripper;
  FakeGlove glove;
  FakeByteLink link;
  FakeNvStore store;
  FakeRandom random;
  /// The HAL with every device present.
  Hal hal() { return Hal{clock, link, store, {&arm, &gripper, &glove}, "fake", &random}; }
  /// Advances fake time and the fake devices by dt_us.
  void advance(uint64_t dt_us) {
    clock.now_us += dt_us;
    arm.step(dt_us * 1e-6);
    gripper.step(dt_us * 1e-6);
  }
};

}  // namespace apprentice::hal::fake
