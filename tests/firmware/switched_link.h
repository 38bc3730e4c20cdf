// A fake byte link whose peer can come and go, for the link session's tests.
#pragma once
#include "hal/fake/fake_hal.h"

namespace apprentice::fw::testing {

struct SwitchedLink final : hal::ByteLink {
  hal::fake::FakeByteLink bytes;
  bool peer = true;
  size_t read(uint8_t* buf, size_t max) override { return bytes.read(buf, max); }
  size_t writable() const override { return bytes.writable(); }
  size_t write(const uint8_t* buf, size_t n) override { return bytes.write(buf, n); }
  bool connected() const override { return peer; }
};

}  // namespace apprentice::fw::testing
