# The host's end of the firmware link and the sim endpoint: URLs, TCP and serial transports,
# framing (reusing wire/: COBS, CRC-32 and frame decoder), LinkClient and SimClient.
add_library(apprentice_link_host STATIC link_url.cc transport.cc framing.cc link_client.cc
  sim_client.cc glove_stream.cc)
target_include_directories(apprentice_link_host PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_link_host PUBLIC apprentice_wire apprentice_proto_host
  apprentice_schema apprentice_common Threads::Threads)
apprentice_warnings(apprentice_link_host)
