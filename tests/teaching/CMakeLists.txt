# Teaching by demonstration: scripts and the teaching experiment's moves (fast); a recorded
# demonstration on apprentice-firmware with ground truth refused, observed by glove and camera.
apprentice_test(teaching_tests SOURCES teaching_script_test.cc LIBS apprentice_teaching)
apprentice_test(teaching_record_tests SOURCES demonstration_recording_test.cc
  LIBS apprentice_teaching apprentice_synthetic_sources LABELS sim)
target_compile_definitions(teaching_record_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
if(TARGET apprentice-firmware)
  add_dependencies(teaching_record_tests apprentice-firmware)
endif()
