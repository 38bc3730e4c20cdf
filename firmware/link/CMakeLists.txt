# The firmware's end of the link: the nanopb Envelope endpoint over a hal::ByteLink, on top
# of the shared wire code.
add_library(apprentice_fw_link STATIC endpoint.cc)
target_include_directories(apprentice_fw_link PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_fw_link PUBLIC apprentice_wire apprentice_proto_nanopb apprentice_hal)
apprentice_warnings(apprentice_fw_link)
apprentice_firmware_flags(apprentice_fw_link)
