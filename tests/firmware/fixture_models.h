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
#include "proto/link.npb.h"
#include "proto/schema_hash.h"

namespace apprentice::fw::testing {

/// The parts of a model of n states that are not its SVMs: the tests' kernel and sigmoid
/// widths, xi and dead zone, A with 0.7 on the diagonal and the rest shared evenly, pi uniform.
inline void setModelHeader(apprentice_fixture_FixtureModel& m, int n, float xi = 0.8f) {
  m = apprentice_fixture_FixtureModel_init_zero;
  m.schema_hash = proto::kFixtureSchemaHash;
  m.kernel_sigma = 2.0f;
  m.sigmoid_sigma = 0.5f;
  m.xi = xi;
  m.dead_zone_m = 0.02f;
  m.states_count = static_cast<pb_size_t>(n);
  m.transition_count = static_cast<pb_size_t>(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m.transition[i * n + j] = i == j ? 0.7f : 0.3f / (n - 1);
  m.initial_count = static_cast<pb_size_t>(n);
  for (int i = 0; i < n; ++i) m.initial[i] = 1.0f / n;
}

inline std::unique_ptr<apprentice_fixture_FixtureModel> lineStatesModel(
    const std::vector<std::array<float, 3>>& dirs, float xi = 0.8f) {
  auto m = std::make_unique<apprentice_fixture_FixtureModel>();
  const int n = static_cast<int>(dirs.size());
  setModelHeader(*m, n, xi);
  for (int i = 0; i < n; ++i) {
    auto& s = m->states[i];
    s.direction_count = 3;
    for (int k = 0; k < 3; ++k) s.direction[k] = dirs[i][k];
    s.coefficients_count = static_cast<pb_size_t>(n);
    s.support_vectors_count = static_cast<pb_size_t>(3 * n);
    for (int j = 0; j < n; ++j) {
      s.coefficients[j] = j == i ? 8.0f : -8.0f / (n - 1);
      for (int k = 0; k < 3; ++k) s.support_vectors[3 * j + k] = dirs[j][k];
    }
    s.bias = 0.0f;
  }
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
