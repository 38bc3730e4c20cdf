# The wire code: COBS, CRC-32 and frames, as firmware, simulator and host all use them.
apprentice_test(wire_tests SOURCES cobs_test.cc crc32_test.cc frame_test.cc sha256_test.cc link_auth_test.cc LIBS apprentice_wire)
