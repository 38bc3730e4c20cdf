# The closed-loop simulated operator (sim/operator). Tests are registered as
# operator_<binary>.<Suite>.<Test>, so `ctest -R ^operator_` selects them.
function(operator_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${APPRENTICE_ROOT})
  apprentice_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "operator_"
    PROPERTIES ENVIRONMENT "APPRENTICE_BUILD_DIR=${CMAKE_BINARY_DIR}")
endfunction()

set(OPERATOR_CLOSED_LOOP_LIBS apprentice_sim_operator apprentice_firmware apprentice_sim_board
  apprentice_hal_fake apprentice_fixture)

# Against a kinematic end effector.
operator_test(teleoperator_test apprentice_sim_operator apprentice_fixture)
# On the simulated arm through the firmware's teleoperation (in-process, firmware time). Its
# tests share five recorded demonstrations and the model trained on them (SetUpTestSuite), so
# ctest runs the binary once as one test rather than once per TEST.
add_executable(operator_closed_loop_test operator_closed_loop_test.cc)
target_link_libraries(operator_closed_loop_test PRIVATE ${OPERATOR_CLOSED_LOOP_LIBS} GTest::gtest
  GTest::gmock GTest::gtest_main)
target_include_directories(operator_closed_loop_test PRIVATE ${APPRENTICE_ROOT})
apprentice_warnings(operator_closed_loop_test)
add_test(NAME operator_closed_loop_test COMMAND operator_closed_loop_test)
set_tests_properties(operator_closed_loop_test PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_600}
  ENVIRONMENT "APPRENTICE_BUILD_DIR=${CMAKE_BINARY_DIR}")

# Measurement tool for docs/operator.md (not a test, not registered with ctest).
add_executable(operator_report operator_report.cc)
target_link_libraries(operator_report PRIVATE ${OPERATOR_CLOSED_LOOP_LIBS} GTest::gtest)
target_include_directories(operator_report PRIVATE ${APPRENTICE_ROOT})
apprentice_warnings(operator_report)

# The sim-endpoint requests over a socket to apprentice-firmware.
operator_test(operator_endpoint_test apprentice_robot apprentice_link_host)
add_dependencies(operator_endpoint_test apprentice-firmware)
