// What the wire tests share: byte strings, and what an encoder writes into a buffer.
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace apprentice::wire::testing {

using Bytes = std::vector<uint8_t>;

/// The bytes encode(out, cap) writes into a buffer of cap bytes; it returns their count,
/// which must not be 0 (a failure).
template <typename Encode>
Bytes written(size_t cap, Encode&& encode) {
  Bytes out(cap);
  const size_t n = encode(out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

}  // namespace apprentice::wire::testing
