apprentice_test(task_tests
  SOURCES geometry_test.cc predicates_test.cc planner_test.cc generalization_test.cc
          thesis_examples_test.cc bad_input_test.cc pddl_test.cc planner_bench_test.cc
  LIBS apprentice_task)
target_compile_definitions(task_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
