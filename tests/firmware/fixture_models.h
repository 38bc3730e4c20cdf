// Small fixture models for tests: line states along given unit directions, each SVM with a
// positive support vector on its own direction and negative ones on the others.
#pragma once
#include <pb_encode.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "proto/fixture.npb.h"
#include "tests/firmware/fixture_model_builders.h"
#include "proto/link.npb.h"
#include "proto/schema_hash.h"

namespace apprentice::fw::testing {

inline std::unique_ptr<apprentice_fixture_FixtureModel> lineStatesModel(
    const std::vector<std::array<float, 3>>& dirs, float xi = 0.8f) {
  auto m = std::make_unique<apprentice_fixture_FixtureModel>();
  constexpr size_t kMaxStates = sizeof(m->states) / sizeof(m->states[0]);
  float d[kMaxStates][3] = {};
  const int n = static_cast<int>(std::min(dirs.size(), kMaxStates));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) d[i][k] = dirs[i][k];
  fillLineStatesModel(*m, d, n, xi);
  return m;
}

inline std::vector<uint8_t> encodeModel(const apprentice_fixture_FixtureModel& m) {
  std::vector<uint8_t> buf(apprentice_fixture_FixtureModel_size);
  pb_ostream_t os = pb_ostream_from_buffer(buf.data(), buf.size());
  pb_encode(&os, apprentice_fixture_FixtureModel_fields, &m);
  buf.resize(os.bytes_written);
  return buf;
}

/// Uploads a model image over the link in ModelChunks of `chunk` bytes, one tick per chunk, on
/// any harness with send(), tick() and ackFor(); returns the last ack (the first not OK).
template <class Harness>
apprentice_link_CommandAck uploadModel(Harness& h, const std::vector<uint8_t>& image, uint32_t crc,
                                       uint32_t kind = 1, size_t chunk = 200) {
  apprentice_link_CommandAck last{};
  for (size_t off = 0; off < image.size(); off += chunk) {
    apprentice_link_Envelope e = apprentice_link_Envelope_init_zero;
    e.which_body = apprentice_link_Envelope_model_chunk_tag;
    auto& c = e.body.model_chunk;
    c.kind = kind;
    c.total_size = static_cast<uint32_t>(image.size());
    c.total_crc32 = crc;
    c.offset = static_cast<uint32_t>(off);
    c.data.size = static_cast<pb_size_t>(std::min(chunk, image.size() - off));
    std::memcpy(c.data.bytes, image.data() + off, c.data.size);
    const uint32_t seq = h.send(e);
    h.tick();
    if (!h.ackFor(seq)) {
      ADD_FAILURE() << "no ack for chunk at " << off;
      break;
    }
    last = *h.ackFor(seq);
    if (last.result != apprentice_link_Result_RESULT_OK) break;
  }
  return last;
}

}  // namespace apprentice::fw::testing
