# The Cortex-M7 configuration's stand-ins for the host packages the firmware libraries link
# (APPRENTICE_TARGET_M7=ON, cmake/arm-none-eabi.cmake): the same target names as on the host,
# so hal/, wire/, firmware/ and proto/'s nanopb half build from their own CMakeLists unchanged.
#   protobuf::protoc                 the build machine's protoc (it runs there, with the nanopb plugin)
#   Eigen3::Eigen                    Debian's headers (fixed-size Eigen is header-only)
#   nanopb::protobuf-nanopb-static   nanopb's runtime compiled for the target from the three C
#                                    files of Debian's nanopb source package (Debian ships it
#                                    prebuilt only for the build machine)

find_program(APPRENTICE_PROTOC protoc REQUIRED)
find_program(APPRENTICE_PROTOC_GEN_NANOPB protoc-gen-nanopb REQUIRED)
add_executable(protobuf::protoc IMPORTED GLOBAL)
set_target_properties(protobuf::protoc PROPERTIES IMPORTED_LOCATION ${APPRENTICE_PROTOC})

set(APPRENTICE_EIGEN_INCLUDE_DIR /usr/include/eigen3 CACHE PATH "Eigen 3.4 headers")
if(NOT EXISTS ${APPRENTICE_EIGEN_INCLUDE_DIR}/Eigen/Core)
  message(FATAL_ERROR "no Eigen headers in ${APPRENTICE_EIGEN_INCLUDE_DIR} (Debian: libeigen3-dev)")
endif()
add_library(Eigen3::Eigen INTERFACE IMPORTED GLOBAL)
set_target_properties(Eigen3::Eigen PROPERTIES
  INTERFACE_SYSTEM_INCLUDE_DIRECTORIES ${APPRENTICE_EIGEN_INCLUDE_DIR}
  INTERFACE_INCLUDE_DIRECTORIES ${APPRENTICE_EIGEN_INCLUDE_DIR})

# The nanopb version the generator on the build machine is (Debian 12: 0.4.7); generated code
# and runtime must be the same release.
set(APPRENTICE_NANOPB_VERSION 0.4.7)
set(APPRENTICE_NANOPB_SOURCE_DIR "" CACHE PATH
  "nanopb ${APPRENTICE_NANOPB_VERSION} source tree (scripts/build-target.sh unpacks Debian's)")
foreach(f pb_common.c pb_decode.c pb_encode.c pb.h)
  if(NOT EXISTS "${APPRENTICE_NANOPB_SOURCE_DIR}/${f}")
    message(FATAL_ERROR "APPRENTICE_NANOPB_SOURCE_DIR='${APPRENTICE_NANOPB_SOURCE_DIR}' has no ${f}: "
      "run scripts/build-target.sh, which unpacks Debian's nanopb source package")
  endif()
endforeach()
file(STRINGS "${APPRENTICE_NANOPB_SOURCE_DIR}/pb.h" version_line REGEX "#define NANOPB_VERSION")
if(NOT version_line MATCHES "nanopb-${APPRENTICE_NANOPB_VERSION}\"")
  message(FATAL_ERROR "${APPRENTICE_NANOPB_SOURCE_DIR} is not nanopb ${APPRENTICE_NANOPB_VERSION}: ${version_line}")
endif()
# Without PB_ENABLE_MALLOC (Debian's host library has it): the schema has no pointer field,
# and the target's runtime then cannot reference an allocator at all.
add_library(apprentice_nanopb_runtime STATIC
  ${APPRENTICE_NANOPB_SOURCE_DIR}/pb_common.c ${APPRENTICE_NANOPB_SOURCE_DIR}/pb_decode.c
  ${APPRENTICE_NANOPB_SOURCE_DIR}/pb_encode.c)
target_include_directories(apprentice_nanopb_runtime SYSTEM PUBLIC ${APPRENTICE_NANOPB_SOURCE_DIR})
add_library(nanopb::protobuf-nanopb-static ALIAS apprentice_nanopb_runtime)

# apprentice_m7_image(target linker_script specs): links target as an ELF image for the board:
# the memory map of linker_script, newlib-nano, and specs (nosys: no system calls at all;
# the test image makes its semihosting calls itself). Prints arm-none-eabi-size after the link
# and leaves a map file beside the image.
function(apprentice_m7_image target script specs)
  set_target_properties(${target} PROPERTIES SUFFIX .elf)
  target_link_options(${target} PRIVATE -T${script} -nostartfiles --specs=nano.specs
    --specs=${specs}.specs -Wl,--gc-sections -Wl,-Map=$<TARGET_FILE:${target}>.map
    -Wl,--print-memory-usage)
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${script})
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${target}> VERBATIM)
endfunction()
