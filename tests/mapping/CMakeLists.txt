apprentice_test(mapping_tests
  SOURCES navigation_graph_test.cc route_planner_test.cc zoom_cover_test.cc
          triangulation_test.cc map_file_test.cc map_plot_test.cc
  LIBS apprentice_mapping)

# SLAM, localization and following on the simulated home: the tests join host/mapping and
# sim/home through the tour of the command line (host/cli/home_tour.h, apprentice_home_tour),
# as does the measurement tool home_slam_eval (not a test).
apprentice_test(mapping_slam_tests
  SOURCES slam_test.cc
  LIBS apprentice_home_tour apprentice_mapping apprentice_sim_home)
target_compile_definitions(mapping_slam_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
add_executable(home_slam_eval home_slam_eval.cc)
target_link_libraries(home_slam_eval PRIVATE apprentice_home_tour apprentice_mapping apprentice_sim_home
  opencv_imgcodecs)
target_include_directories(home_slam_eval PRIVATE ${APPRENTICE_ROOT})
target_compile_definitions(home_slam_eval PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
apprentice_warnings(home_slam_eval)
