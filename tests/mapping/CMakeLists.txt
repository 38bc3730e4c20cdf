apprentice_test(mapping_tests
  SOURCES navigation_graph_test.cc
  LIBS apprentice_mapping)
