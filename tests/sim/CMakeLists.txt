# The simulator's tests. Like apprentice_test(), but every ctest name starts with "sim_" so
# that `ctest -R ^sim_` selects exactly these.
function(sim_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${APPRENTICE_ROOT})
  target_compile_definitions(${name} PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
  apprentice_warnings(${name})
  gtest_discover_tests(${name} TEST_PREFIX "sim_" DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "sim" ENVIRONMENT "APPRENTICE_BUILD_DIR=${CMAKE_BINARY_DIR}")
endfunction()

sim_test(sim_world_test SOURCES sim_world_test.cc LIBS apprentice_sim_robot)
sim_test(sim_grasp_test SOURCES sim_grasp_test.cc LIBS apprentice_sim_robot)
sim_test(sim_hal_test SOURCES sim_hal_test.cc LIBS apprentice_sim_board)
sim_test(sim_cameras_test SOURCES sim_cameras_test.cc LIBS apprentice_sim_board opencv_calib3d)

# Real-time factor of the simulator (Google Benchmark; not a test):
#   build-sim/tests/sim/sim_benchmark --benchmark_filter=RealTimeFactor
if(APPRENTICE_BUILD_BENCHMARKS)
  add_executable(sim_benchmark sim_benchmark.cc)
  target_link_libraries(sim_benchmark PRIVATE apprentice_sim_robot benchmark::benchmark)
  target_include_directories(sim_benchmark PRIVATE ${APPRENTICE_ROOT})
  apprentice_warnings(sim_benchmark)
endif()
