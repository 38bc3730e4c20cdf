# Teaching by demonstration: scripts and the teaching experiment's moves (fast); a recorded
# demonstration on apprentice-firmware with ground truth refused, observed by glove and camera.
apprentice_test(teaching_tests SOURCES teaching_script_test.cc LIBS apprentice_teaching)
apprentice_test(teaching_record_tests SOURCES demonstration_recording_test.cc
  LIBS apprentice_teaching apprentice_synthetic_sources LABELS sim LOCKS robot_with_camera)
target_compile_definitions(teaching_record_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
if(TARGET apprentice-firmware)
  add_dependencies(teaching_record_tests apprentice-firmware)
endif()

# The observation figure of the README (not a ctest: tens of demonstrations).
add_executable(recording_report recording_report.cc)
target_link_libraries(recording_report PRIVATE apprentice_teaching apprentice_synthetic_sources)
apprentice_warnings(recording_report)
if(TARGET apprentice-firmware)
  add_dependencies(recording_report apprentice-firmware)
endif()

# teach eval and teach imitate through the command line (minutes: simulators, cameras, runs).
apprentice_test(teaching_loop_tests SOURCES teach_loop_test.cc LIBS apprentice_teaching LABELS sim LOCKS robot_with_camera)
target_compile_definitions(teaching_loop_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
add_dependencies(teaching_loop_tests apprentice apprentice-firmware)
