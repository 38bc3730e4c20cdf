# The apprentice executable: main.cc plus one <area>_commands.cc per area, each linked to its
# area's library. It is the one host target that may link the simulator's synthetic-data
# generators it offers as commands (glove synth, vision make-benchmark/bench).
add_executable(apprentice
  main.cc bench_link_commands.cc fixture_commands.cc grasp_commands.cc robot_commands.cc
  task_commands.cc task_run_commands.cc vision_commands.cc)
target_link_libraries(apprentice PRIVATE
  apprentice_host_common apprentice_link_host apprentice_robot apprentice_task
  apprentice_task_robot apprentice_vision apprentice_grasp apprentice_fixture
  apprentice_fixture_robot
  apprentice_sim_human_hand apprentice_sim_camera
  CLI11::CLI11)
apprentice_warnings(apprentice)
set_target_properties(apprentice PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
