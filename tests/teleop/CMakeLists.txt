# Teleoperation by a person (host/teleop): the window-independent logic (hand input, the
# drawing's projections, the path camera, the recording) as unit tests, and
# `apprentice teleop` under Xvfb driven by scripted mouse and key events.
apprentice_test(teleop_tests SOURCES hand_input_test.cc teleop_view_test.cc path_camera_test.cc person_run_test.cc
  LIBS apprentice_teleop)

# Prints a recorded FixtureRun's tool and hand motion for the Xvfb test.
add_executable(teleop_run_summary run_summary.cc)
target_link_libraries(teleop_run_summary PRIVATE apprentice_fixture_robot)
target_include_directories(teleop_run_summary PRIVATE ${APPRENTICE_ROOT})
apprentice_warnings(teleop_run_summary)

add_test(NAME teleop_under_xvfb
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/teleop_xvfb_test.sh $<TARGET_FILE:apprentice> $<TARGET_FILE:teleop_run_summary>
          ${CMAKE_CURRENT_BINARY_DIR}/xvfb)
set_tests_properties(teleop_under_xvfb PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_600} RESOURCE_LOCK robot_with_camera LABELS sim)
