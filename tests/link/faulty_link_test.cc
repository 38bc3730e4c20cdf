// The simulator's link faults: the spec parser's refusals, and each fault on its own over an
// in-memory link with a fake firmware clock.
#include "sim/link/faulty_byte_link.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "common/error.h"
#include "hal/fake/fake_hal.h"

namespace apprentice::sim {
namespace {

using ::testing::HasSubstr;

/// Both ends of a link in memory: what the firmware writes goes to `sent`, `arriving` is what
/// it reads.
struct MemoryLink final : SimByteLink {
  std::vector<uint8_t> sent, arriving;
  size_t read(uint8_t* buf, size_t max) override {
    const size_t n = std::min(max, arriving.size());
    std::copy(arriving.begin(), arriving.begin() + long(n), buf);
    arriving.erase(arriving.begin(), arriving.begin() + long(n));
    return n;
  }
  size_t writable() const override { return 1 << 20; }
  size_t write(const uint8_t* buf, size_t n) override {
    sent.insert(sent.end(), buf, buf + n);
    return n;
  }
  std::string url() const override { return "memory"; }
};

struct Faulty {
  hal::fake::FakeClock clock;
  MemoryLink* mem;
  std::unique_ptr<FaultyByteLink> link;
  explicit Faulty(const std::string& spec) {
    auto m = std::make_unique<MemoryLink>();
    mem = m.get();
    link = std::make_unique<FaultyByteLink>(std::move(m), parseLinkFaults(spec), &clock);
  }
  std::vector<uint8_t> readAll() {
    std::vector<uint8_t> out(1 << 16);
    out.resize(link->read(out.data(), out.size()));
    return out;
  }
};

std::vector<uint8_t> bytes(size_t n) {
  std::vector<uint8_t> b(n);
  for (size_t i = 0; i < n; ++i) b[i] = uint8_t(i * 31 + 7);
  return b;
}

TEST(LinkFaults, TheSpecIsParsedAndBadOnesRefusedByName) {
  const LinkFaults f = parseLinkFaults("loss=0.01,flip=0.001,dup=0.002,burst=0.0001,burst_bytes=64,delay_s=0.005,"
                                       "stall_every_s=10,stall_s=2,seed=7");
  EXPECT_DOUBLE_EQ(f.loss, 0.01);
  EXPECT_DOUBLE_EQ(f.flip, 0.001);
  EXPECT_DOUBLE_EQ(f.duplicate, 0.002);
  EXPECT_EQ(f.burst_bytes, 64);
  EXPECT_DOUBLE_EQ(f.stall_s, 2.0);
  EXPECT_EQ(f.seed, 7u);
  EXPECT_FALSE(parseLinkFaults("").any());
  const std::pair<const char*, const char*> bad[] = {
      {"loss=2", "probability"},        {"jitter=1", "unknown key 'jitter'"}, {"loss", "key=value"},
      {"delay_s=-1", ">= 0"},           {"flip=abc", "not a number"},        {"burst_bytes=0.5", "whole number"},
      {"stall_every_s=1,stall_s=2", "shorter"},
  };
  for (const auto& [spec, why] : bad)
    EXPECT_THAT([&] { parseLinkFaults(spec); }, ::testing::ThrowsMessage<Error>(HasSubstr(why))) << spec;
}

TEST(LinkFaults, LossFlipsAndDuplicatesComeAtTheirRatesBothWays) {
  Faulty f("loss=0.05,flip=0.02,dup=0.01,seed=3");
  const auto data = bytes(100000);
  f.mem->arriving = data;
  std::vector<uint8_t> got;
  for (std::vector<uint8_t> r; !(r = f.readAll()).empty();) got.insert(got.end(), r.begin(), r.end());
  const auto& c = f.link->counters();
  EXPECT_EQ(c.bytes, data.size());
  EXPECT_NEAR(double(c.lost) / double(c.bytes), 0.05, 0.005);
  EXPECT_NEAR(double(c.flipped) / double(c.bytes), 0.02 * 0.95, 0.003);
  EXPECT_NEAR(double(c.duplicated) / double(c.bytes), 0.01 * 0.95, 0.002);
  EXPECT_EQ(got.size(), c.bytes - c.lost + c.duplicated);
  f.link->write(data.data(), 1000);
  EXPECT_LT(f.mem->sent.size(), 1000u);  // the other way too
}

TEST(LinkFaults, ABurstLosesItsBytesInARow) {
  Faulty f("burst=0.001,burst_bytes=50,seed=5");
  f.mem->arriving = bytes(200000);
  while (!f.readAll().empty()) {
  }
  const auto& c = f.link->counters();
  EXPECT_GT(c.bursts, 100u);
  EXPECT_LE(c.lost, c.bursts * 50);
  EXPECT_GE(c.lost, (c.bursts - 1) * 50);
}

TEST(LinkFaults, DelayedBytesWaitForFirmwareTime) {
  Faulty f("delay_s=0.01");
  f.mem->arriving = bytes(10);
  EXPECT_TRUE(f.readAll().empty());
  f.clock.now_us += 9999;
  EXPECT_TRUE(f.readAll().empty());
  f.clock.now_us += 1;
  EXPECT_EQ(f.readAll(), bytes(10));
  const auto out = bytes(5);
  f.link->write(out.data(), out.size());
  EXPECT_TRUE(f.mem->sent.empty());
  f.clock.now_us += 10000;
  f.readAll();
  EXPECT_EQ(f.mem->sent, out);
}

TEST(LinkFaults, AStallPassesNothingEitherWayThenEverything) {
  Faulty f("stall_every_s=1,stall_s=0.2");
  f.clock.now_us = 1000000;  // the first stall starts one period after power-up
  f.mem->arriving = bytes(10);
  EXPECT_TRUE(f.readAll().empty());
  const auto out = bytes(4);
  EXPECT_EQ(f.link->write(out.data(), out.size()), out.size());
  EXPECT_TRUE(f.mem->sent.empty());
  f.clock.now_us = 1200000;
  EXPECT_EQ(f.readAll(), bytes(10));
  EXPECT_EQ(f.mem->sent, out);
  EXPECT_EQ(f.link->counters().stalls, 1u);
  EXPECT_EQ(f.link->counters().lost, 0u);
}

TEST(LinkFaults, TheSameSeedGivesTheSameFaults) {
  auto run = [](const char* spec) {
    Faulty f(spec);
    f.mem->arriving = bytes(5000);
    std::vector<uint8_t> got;
    for (std::vector<uint8_t> r; !(r = f.readAll()).empty();) got.insert(got.end(), r.begin(), r.end());
    return got;
  };
  EXPECT_EQ(run("loss=0.1,flip=0.1,seed=9"), run("loss=0.1,flip=0.1,seed=9"));
  EXPECT_NE(run("loss=0.1,flip=0.1,seed=9"), run("loss=0.1,flip=0.1,seed=10"));
}

}  // namespace
}  // namespace apprentice::sim
