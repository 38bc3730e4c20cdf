# The one schema language (DESIGN.md): every .proto here is compiled with libprotobuf for the
# host; link.proto is also compiled with nanopb for the firmware, from the same file.
file(GLOB APPRENTICE_PROTOS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.proto)
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${GEN}/host/proto ${GEN}/nanopb/proto)

# ---- host: libprotobuf C++ for every schema (not in the Cortex-M7 configuration) --------
if(NOT APPRENTICE_TARGET_M7)
set(HOST_SRCS)
foreach(p ${APPRENTICE_PROTOS})
  get_filename_component(name ${p} NAME_WE)
  list(APPEND HOST_SRCS ${GEN}/host/proto/${name}.pb.cc)
  add_custom_command(
    OUTPUT ${GEN}/host/proto/${name}.pb.cc ${GEN}/host/proto/${name}.pb.h
    COMMAND protobuf::protoc --proto_path=${APPRENTICE_ROOT} --cpp_out=${GEN}/host ${p}
    DEPENDS ${p} protobuf::protoc
    COMMENT "protoc (host) ${name}.proto")
endforeach()
add_library(apprentice_proto_host STATIC ${HOST_SRCS})
target_include_directories(apprentice_proto_host PUBLIC ${GEN}/host)
target_link_libraries(apprentice_proto_host PUBLIC protobuf::libprotobuf)
set_target_properties(apprentice_proto_host PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# ---- schema hash: both sides compile in the same 32-bit hash of link.proto + link.options --
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/link.proto LINK_PROTO_TEXT)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/link.options LINK_OPTIONS_TEXT)
string(SHA256 LINK_SCHEMA_SHA "${LINK_PROTO_TEXT}${LINK_OPTIONS_TEXT}")
string(SUBSTRING ${LINK_SCHEMA_SHA} 0 8 LINK_SCHEMA_HASH)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/fixture.proto FIXTURE_PROTO_TEXT)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/fixture.options FIXTURE_OPTIONS_TEXT)
string(SHA256 FIXTURE_SCHEMA_SHA "${FIXTURE_PROTO_TEXT}${FIXTURE_OPTIONS_TEXT}")
string(SUBSTRING ${FIXTURE_SCHEMA_SHA} 0 8 FIXTURE_SCHEMA_HASH)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS link.proto link.options
  fixture.proto fixture.options)
configure_file(schema_hash.h.in ${GEN}/common/proto/schema_hash.h @ONLY)
add_library(apprentice_schema INTERFACE)
target_include_directories(apprentice_schema INTERFACE ${GEN}/common)

# ---- firmware: nanopb C for link.proto and fixture.proto (files end in .npb.h so they
# never shadow host code)
set(NANOPB_SRCS)
foreach(name link fixture)
  list(APPEND NANOPB_SRCS ${GEN}/nanopb/proto/${name}.npb.c)
  add_custom_command(
    OUTPUT ${GEN}/nanopb/proto/${name}.npb.c ${GEN}/nanopb/proto/${name}.npb.h
    COMMAND protobuf::protoc --proto_path=${APPRENTICE_ROOT}
            --plugin=protoc-gen-nanopb=/usr/bin/protoc-gen-nanopb
            "--nanopb_opt=-e.npb" --nanopb_out=${GEN}/nanopb
            ${CMAKE_CURRENT_SOURCE_DIR}/${name}.proto
    # A pb_callback_t would mean a field without a bound: fail the build.
    COMMAND ${CMAKE_COMMAND} -DHEADER=${GEN}/nanopb/proto/${name}.npb.h
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_callbacks.cmake
    DEPENDS ${name}.proto ${name}.options check_no_callbacks.cmake
    WORKING_DIRECTORY ${APPRENTICE_ROOT}  # nanopb finds proto/NAME.options from here
    COMMENT "nanopb (firmware) ${name}.proto")
endforeach()
add_library(apprentice_proto_nanopb STATIC ${NANOPB_SRCS})
target_include_directories(apprentice_proto_nanopb PUBLIC ${GEN}/nanopb)
target_link_libraries(apprentice_proto_nanopb PUBLIC nanopb::protobuf-nanopb-static apprentice_schema)
