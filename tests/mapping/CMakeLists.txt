apprentice_test(mapping_tests
  SOURCES navigation_graph_test.cc route_planner_test.cc zoom_cover_test.cc
          triangulation_test.cc map_file_test.cc
  LIBS apprentice_mapping)
