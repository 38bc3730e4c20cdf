# What host and simulator share: the one error type and data files (atomic writes, protobuf
# binary and JSON). Below both: it includes nothing of host/ or sim/.
add_library(apprentice_common STATIC files.cc link_key.cc)
target_include_directories(apprentice_common PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_common PUBLIC protobuf::libprotobuf)
apprentice_warnings(apprentice_common)
