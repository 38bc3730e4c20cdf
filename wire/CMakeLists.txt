# The wire code every side of the link shares (DESIGN.md "The link"): COBS, CRC-32 and the
# frame codec. Plain C++ without heap, exceptions or RTTI, built with the firmware's rules, so
# firmware, simulator and host all run these same lines.
add_library(apprentice_wire STATIC cobs.cc crc32.cc frame.cc sha256.cc link_auth.cc)
target_include_directories(apprentice_wire PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_wire PUBLIC apprentice_proto_nanopb)
apprentice_warnings(apprentice_wire)
apprentice_firmware_flags(apprentice_wire)
set_target_properties(apprentice_wire PROPERTIES POSITION_INDEPENDENT_CODE ON)
