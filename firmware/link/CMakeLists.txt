# The firmware side of the link: COBS, CRC-32, framing and the nanopb Envelope endpoint.
# Plain C++ without heap, exceptions or RTTI, so the host reuses cobs/crc32/frame as they are.
add_library(apprentice_fw_link STATIC cobs.cc crc32.cc frame.cc endpoint.cc)
target_include_directories(apprentice_fw_link PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_fw_link PUBLIC apprentice_proto_nanopb apprentice_hal)
apprentice_warnings(apprentice_fw_link)
apprentice_firmware_flags(apprentice_fw_link)
set_target_properties(apprentice_fw_link PROPERTIES POSITION_INDEPENDENT_CODE ON)
