# The apprentice executable: main.cc plus one <area>_commands.cc per area, each linked to its
# area's library. host/cli is the one host folder that may link the simulator's
# synthetic-data generators it offers as commands (glove synth, grasp eval's emulated users,
# vision make-benchmark/bench), through apprentice_synthetic_sources, and the simulated home
# that map follow tours, through apprentice_home_tour.

# How every command prints its report message (JSON or text); tests print reports with it too.
add_library(apprentice_report_output STATIC report_output.cc)
target_include_directories(apprentice_report_output PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_report_output PUBLIC apprentice_common apprentice_proto_host)
apprentice_warnings(apprentice_report_output)

# The simulator's synthetic-data generators as the grasp and vision experiments' sources.
add_library(apprentice_synthetic_sources STATIC synthetic_sources.cc)
target_include_directories(apprentice_synthetic_sources PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_synthetic_sources PUBLIC apprentice_grasp apprentice_vision
  apprentice_sim_human_hand apprentice_sim_camera apprentice_common)
apprentice_warnings(apprentice_synthetic_sources)

# The tour of the simulated home (sim/home) joined to the host's SLAM, following and graph
# (host/mapping): map follow, and the mapping tests and home_slam_eval, use this one copy.
add_library(apprentice_home_tour STATIC home_tour.cc)
target_include_directories(apprentice_home_tour PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_home_tour PUBLIC apprentice_mapping apprentice_sim_home apprentice_common)
apprentice_warnings(apprentice_home_tour)

add_executable(apprentice
  main.cc robot_connection.cc bench_link_commands.cc camera_commands.cc perception_commands.cc fixture_commands.cc grasp_commands.cc grasp_quality_command.cc grasp_map_commands.cc robot_commands.cc
  teleop_command.cc
  task_commands.cc task_run_commands.cc teach_commands.cc vision_commands.cc map_commands.cc)
target_link_libraries(apprentice PRIVATE
  apprentice_report_output apprentice_synthetic_sources apprentice_host_common
  apprentice_link_host apprentice_robot apprentice_task apprentice_task_robot apprentice_vision
  apprentice_grasp apprentice_fixture apprentice_fixture_robot apprentice_teaching apprentice_teleop
  apprentice_mapping apprentice_home_tour apprentice_sim_human_hand apprentice_sim_camera
  CLI11::CLI11)
# map follow's default home, when the current directory has no examples/.
set_source_files_properties(map_commands.cc PROPERTIES
  COMPILE_DEFINITIONS APPRENTICE_EXAMPLES_DIR="${APPRENTICE_ROOT}/examples")
apprentice_warnings(apprentice)
set_target_properties(apprentice PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
