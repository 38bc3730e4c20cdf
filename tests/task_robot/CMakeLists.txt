# Task execution on the simulated arm: scene mapping and the imitation scenes (fast, no
# simulator), and one end-to-end run of a two-object task on apprentice-firmware.
apprentice_test(task_robot_mapping_tests SOURCES scene_mapping_test.cc
  LIBS apprentice_task_robot)
apprentice_test(task_robot_run_tests SOURCES task_run_test.cc
  LIBS apprentice_task_robot LABELS sim)
if(TARGET apprentice-firmware)
  add_dependencies(task_robot_run_tests apprentice-firmware)
endif()
