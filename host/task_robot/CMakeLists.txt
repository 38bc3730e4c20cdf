# Task execution on the simulated arm: planner scene <->
# simulator scene, plan / execute / check / re-plan, the imitation experiment (Table 5.2).
add_library(apprentice_task_robot STATIC scene_mapping.cc world_observer.cc task_execution.cc vision_run.cc
  imitation_experiment.cc)
target_include_directories(apprentice_task_robot PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_task_robot PUBLIC apprentice_task apprentice_robot apprentice_host_common
  apprentice_common apprentice_proto_host Eigen3::Eigen)
apprentice_warnings(apprentice_task_robot)
