// Fuzz target: the nanopb decode of a link Envelope (every message the firmware and the host
// exchange) from any payload. A payload that decodes encodes again within the Envelope's
// bound, and the encoding decodes to the same encoding (nanopb's output is canonical).
#include <pb_decode.h>
#include <pb_encode.h>
#include <string.h>

#include "proto/link.npb.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  apprentice_link_Envelope env = apprentice_link_Envelope_init_zero;
  pb_istream_t in = pb_istream_from_buffer(data, size);
  if (!pb_decode(&in, apprentice_link_Envelope_fields, &env)) return 0;
  uint8_t out[apprentice_link_Envelope_size];
  pb_ostream_t os = pb_ostream_from_buffer(out, sizeof(out));
  FUZZ_CHECK(pb_encode(&os, apprentice_link_Envelope_fields, &env));
  apprentice_link_Envelope again = apprentice_link_Envelope_init_zero;
  pb_istream_t in2 = pb_istream_from_buffer(out, os.bytes_written);
  FUZZ_CHECK(pb_decode(&in2, apprentice_link_Envelope_fields, &again));
  uint8_t out2[apprentice_link_Envelope_size];
  pb_ostream_t os2 = pb_ostream_from_buffer(out2, sizeof(out2));
  FUZZ_CHECK(pb_encode(&os2, apprentice_link_Envelope_fields, &again));
  FUZZ_CHECK(os2.bytes_written == os.bytes_written && memcmp(out, out2, os.bytes_written) == 0);
  return 0;
}
