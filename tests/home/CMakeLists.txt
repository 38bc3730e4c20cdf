apprentice_test(home_tests
  SOURCES home_test.cc
  LIBS apprentice_sim_home)
target_compile_definitions(home_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
