# The simulated firmware's link backends (hal::ByteLink over TCP or a pseudo-terminal) and the
# sim-only endpoint server. Host code: may throw during set-up, uses POSIX sockets and ptys.
add_library(apprentice_sim_link STATIC
  tx_queue.cc tcp_server_byte_link.cc pty_byte_link.cc open_firmware_link.cc faulty_byte_link.cc
  sim_endpoint_server.cc)
target_include_directories(apprentice_sim_link PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_sim_link PUBLIC apprentice_hal apprentice_wire
  apprentice_proto_host apprentice_common)
apprentice_warnings(apprentice_sim_link)
