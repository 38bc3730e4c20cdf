#include "firmware/core/dual_slot_store.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firmware/core/params.h"
#include "wire/crc32.h"
#include "hal/fake/fake_hal.h"

namespace apprentice::fw {
namespace {

using Nv = hal::fake::FakeNvStoreT<16384, 1024>;

std::vector<uint8_t> record(uint8_t fill, size_t n) { return std::vector<uint8_t>(n, fill); }

std::vector<uint8_t> readBack(DualSlotStore& s) {
  long n = s.find();
  if (n < 0) return {};
  std::vector<uint8_t> out(static_cast<size_t>(n));
  EXPECT_EQ(s.read(0, out.data(), out.size()), hal::Status::kOk);
  return out;
}

TEST(DualSlotStore, EmptyStoreHasNothing) {
  Nv nv;
  DualSlotStore s(nv, 0, 4096, 0x1234);
  ASSERT_TRUE(s.usable());
  EXPECT_EQ(s.find(), -1);
}

TEST(DualSlotStore, NewestOfTwoWins) {
  Nv nv;
  DualSlotStore s(nv, 0, 4096, 0x1234);
  const auto a = record(0xA1, 100), b = record(0xB2, 300), c = record(0xC3, 50);
  ASSERT_EQ(s.write(a.data(), a.size()), hal::Status::kOk);
  EXPECT_EQ(readBack(s), a);
  ASSERT_EQ(s.write(b.data(), b.size()), hal::Status::kOk);
  EXPECT_EQ(readBack(s), b);
  ASSERT_EQ(s.write(c.data(), c.size()), hal::Status::kOk);
  EXPECT_EQ(readBack(s), c);
  EXPECT_EQ(s.generation(), 3u);
}

// A power cut after any number of programmed bytes leaves either the old record or, once the
// header is complete, the new one: never a mix, never nothing.
TEST(DualSlotStore, PowerCutAtEveryByteKeepsTheOldCopy) {
  const auto old_rec = record(0x11, 700), new_rec = record(0x22, 900);
  for (long cut = 0; cut <= 900 + 16 + 8; cut += 1) {
    Nv nv;
    {
      DualSlotStore s(nv, 0, 4096, 0x1234);
      ASSERT_EQ(s.write(old_rec.data(), old_rec.size()), hal::Status::kOk);
      nv.cut_after_bytes = cut;
      s.write(new_rec.data(), new_rec.size());
    }
    nv.cut_after_bytes = -1;  // power back on
    DualSlotStore after(nv, 0, 4096, 0x1234);
    const auto got = readBack(after);
    if (cut < 900 + 16) EXPECT_EQ(got, old_rec) << "cut after " << cut;
    else EXPECT_EQ(got, new_rec) << "cut after " << cut;
  }
}

TEST(DualSlotStore, CorruptedNewestFallsBackToOlder) {
  Nv nv;
  DualSlotStore s(nv, 0, 4096, 0x1234);
  const auto a = record(0xA1, 64), b = record(0xB2, 64);
  s.write(a.data(), a.size());
  s.write(b.data(), b.size());
  nv.mem[4096 + 16 + 10] = 0x00;  // flip bits in slot 1's payload (b)
  EXPECT_EQ(readBack(s), a);
}

TEST(DualSlotStore, RejectsBadCrcAndOversize) {
  Nv nv;
  DualSlotStore s(nv, 0, 4096, 0x1234);
  const auto a = record(0xA1, 64);
  ASSERT_EQ(s.begin(a.size()), hal::Status::kOk);
  ASSERT_EQ(s.append(a.data(), a.size()), hal::Status::kOk);
  EXPECT_EQ(s.commit(wire::crc32(a.data(), a.size()) ^ 1), hal::Status::kInvalid);
  EXPECT_EQ(s.find(), -1);
  EXPECT_EQ(s.begin(s.capacity() + 1), hal::Status::kInvalid);
  DualSlotStore outside(nv, 8192, 8192, 0x1);
  EXPECT_FALSE(outside.usable());
}

TEST(ParamTable, RangesAndPersistence) {
  Nv nv;
  DualSlotStore s(nv, 0, 4096, 0x5052);
  ParamTable p;
  EXPECT_FLOAT_EQ(p.get(Param::kWatchdog_ms), 250.0f);
  EXPECT_FALSE(p.set(Param::kWatchdog_ms, 1.0f));      // below range
  EXPECT_FALSE(p.set(Param::kWatchdog_ms, NAN));
  EXPECT_TRUE(p.set(Param::kWatchdog_ms, 400.0f));
  ASSERT_EQ(p.save(s), hal::Status::kOk);
  ParamTable q;
  EXPECT_TRUE(q.load(s));
  EXPECT_FLOAT_EQ(q.get(Param::kWatchdog_ms), 400.0f);
  // A copy saved by an older firmware, before the last parameters were appended: its values
  // load, the newer ones keep their defaults. A copy longer than today's table, or not a
  // whole number of values, is not ours and leaves the defaults.
  {
    float old_values[static_cast<int>(Param::kTeleopFilterAlpha)];
    for (int i = 0; i < static_cast<int>(Param::kTeleopFilterAlpha); ++i) old_values[i] = q.get(static_cast<Param>(i));
    old_values[static_cast<int>(Param::kGripForce_n)] = 55.0f;
    DualSlotStore older(nv, 0, 4096, 0x5052);
    ASSERT_EQ(older.write(reinterpret_cast<const uint8_t*>(old_values), sizeof(old_values)), hal::Status::kOk);
    ParamTable r;
    ASSERT_TRUE(r.set(Param::kTeleopFilterAlpha, 0.9f));
    EXPECT_TRUE(r.load(older));
    EXPECT_FLOAT_EQ(r.get(Param::kWatchdog_ms), 400.0f);
    EXPECT_FLOAT_EQ(r.get(Param::kGripForce_n), 55.0f);
    EXPECT_FLOAT_EQ(r.get(Param::kTeleopFilterAlpha), paramInfo(Param::kTeleopFilterAlpha).default_value);
    const uint8_t odd[7] = {1, 2, 3, 4, 5, 6, 7};
    ASSERT_EQ(older.write(odd, sizeof(odd)), hal::Status::kOk);
    ParamTable t;
    EXPECT_FALSE(t.load(older));
    float longer[static_cast<int>(Param::kCount) + 1] = {};
    ASSERT_EQ(older.write(reinterpret_cast<const uint8_t*>(longer), sizeof(longer)), hal::Status::kOk);
    EXPECT_FALSE(t.load(older));
    EXPECT_FLOAT_EQ(t.get(Param::kWatchdog_ms), 250.0f);
  }
  Param found;
  EXPECT_TRUE(findParam("grip.force_n", found));
  EXPECT_EQ(found, Param::kGripForce_n);
  EXPECT_FALSE(findParam("no.such", found));
}

}  // namespace
}  // namespace apprentice::fw
