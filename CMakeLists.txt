cmake_minimum_required(VERSION 3.22)
project(apprentice VERSION 0.1.0 LANGUAGES C CXX)

# Simbody 3.7 headers do not compile as C++20 with g++ 12, so the whole project is C++17.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Set by the asan preset (scripts/sanitize.sh): the instrumented objects are larger than the
# footprint budget, so that check is left to the plain build.
option(APPRENTICE_SANITIZERS "built with -fsanitize (the asan preset)" OFF)
# The long tests' own time limits (APPRENTICE_TIMEOUT_<seconds>): five times as long under the
# sanitizers, whose build runs several times slower.
set(APPRENTICE_TIMEOUT_SCALE 1)
if(APPRENTICE_SANITIZERS)
  set(APPRENTICE_TIMEOUT_SCALE 5)
endif()
foreach(seconds 300 600 1200)
  math(EXPR APPRENTICE_TIMEOUT_${seconds} "${seconds} * ${APPRENTICE_TIMEOUT_SCALE}")
endforeach()

# The Cortex-M7 configuration (docs/target.md): the same tree cross-compiled with
# cmake/arm-none-eabi.cmake, only the firmware's libraries, the board image and the tests that
# run on the emulated board.
option(APPRENTICE_TARGET_M7 "Build only the firmware for the Cortex-M7 (with cmake/arm-none-eabi.cmake)" OFF)
if(APPRENTICE_TARGET_M7)
  set(APPRENTICE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
  include(cmake/Warnings.cmake)
  include(cmake/dependency_rules.cmake)
  include(cmake/target_m7.cmake)
  enable_testing()
  add_subdirectory(proto)     # the nanopb half only
  add_subdirectory(hal)
  add_subdirectory(wire)
  add_subdirectory(firmware)  # with firmware/boards/ (the board image)
  add_subdirectory(tests/target)
  apprentice_check_dependency_rules()
  return()
endif()

option(APPRENTICE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(APPRENTICE_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf 3.21 REQUIRED)
find_package(nanopb REQUIRED)
find_package(Simbody 3.7 REQUIRED)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d ml videoio)
find_package(CLI11 REQUIRED)
find_package(Qhull 8.0 REQUIRED CONFIG)  # libqhull-dev: the reentrant qhull_r for convex hulls
find_package(Threads REQUIRED)
if(APPRENTICE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()
if(APPRENTICE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

include(cmake/Warnings.cmake)
include(cmake/dependency_rules.cmake)

# Every target includes from the repository root: #include "hal/arm.h", "host/task/planner.h".
set(APPRENTICE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(proto)     # schema: nanopb (firmware) and libprotobuf (host) code
add_subdirectory(hal)       # interfaces + fake backend, depends on nothing
add_subdirectory(wire)      # COBS, CRC-32, frames: shared by firmware, sim and host
add_subdirectory(common)    # errors and data files, shared by sim and host
add_subdirectory(firmware)  # no-allocation core: hal + nanopb + fixed-size Eigen
add_subdirectory(sim)       # Simbody HAL backend, emulated human, apprentice-firmware
add_subdirectory(host)      # host libraries and the apprentice CLI
if(APPRENTICE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
apprentice_check_dependency_rules()
