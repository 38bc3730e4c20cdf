# Task execution on the simulated arm: scene mapping and the imitation scenes (fast, no
# simulator), one end-to-end run of a two-object task on apprentice-firmware, and one task of
# the imitation experiment as its report (JSON keys in tests/cli/report_keys/).
apprentice_test(task_robot_mapping_tests SOURCES scene_mapping_test.cc
  LIBS apprentice_task_robot)
apprentice_test(task_robot_run_tests SOURCES task_run_test.cc imitation_report_test.cc
  LIBS apprentice_task_robot apprentice_report_output LABELS sim)
target_compile_definitions(task_robot_run_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
if(TARGET apprentice-firmware)
  add_dependencies(task_robot_run_tests apprentice-firmware)
endif()
# With the robot's own eyes (apprentice-firmware --no-ground-truth): a disturbance recovered by
# camera, F1, one imitation task with vision.
apprentice_test(task_robot_vision_tests SOURCES vision_run_test.cc
  LIBS apprentice_task_robot apprentice_report_output LABELS sim LOCKS robot_with_camera)
target_compile_definitions(task_robot_vision_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
if(TARGET apprentice-firmware)
  add_dependencies(task_robot_vision_tests apprentice-firmware)
endif()
