# Task-level learning (thesis ch. 5): planner, predicates from geometry, free-space search,
# advice, PDDL export, state generation and task generalization.
add_library(apprentice_task STATIC
  geometry.cc scene.cc planning_problem.cc planner.cc pddl.cc
  state_generation.cc task_generalization.cc task_model.cc task_planning.cc bench.cc)
target_include_directories(apprentice_task PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_task PUBLIC apprentice_host_common apprentice_proto_host
  Eigen3::Eigen opencv_core)
apprentice_warnings(apprentice_task)
