// Fuzz target: a virtual-fixture model as the firmware receives it (model upload), decoded and
// checked by VirtualFixture::load. Whatever the bytes, load() either refuses them and keeps
// the model it had, or loads a model whose state estimate and output stay finite and whose
// fixturing factor stays in [0.5, 1].
#include <math.h>

#include "firmware/core/virtual_fixture.h"
#include "proto/schema_hash.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using apprentice::fw::VirtualFixture;
  static VirtualFixture fixture;  // large: not on the stack
  pb_istream_t in = pb_istream_from_buffer(data, size);
  const bool had = fixture.loaded();
  if (fixture.load(in, apprentice::proto::kFixtureSchemaHash) != apprentice::hal::Status::kOk) {
    FUZZ_CHECK(fixture.loaded() == had);
    return 0;
  }
  const float directions[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, -1}, {0.6f, 0.8f, 0}};
  for (int step = 0; step < 8; ++step) {
    const float* x = directions[step % 4];
    const int state = step % 2 ? fixture.observe(x) : fixture.preview(x, 0.5f);
    FUZZ_CHECK(state >= 0 && state < fixture.states());
    const float k = fixture.fixturingFactor();
    FUZZ_CHECK(k >= 0.5f && k <= 1.0f);
    const float v[3] = {0.1f, -0.05f, 0.02f};
    float out[3];
    fixture.apply(v, out);
    for (float o : out) FUZZ_CHECK(isfinite(o));
  }
  return 0;
}
