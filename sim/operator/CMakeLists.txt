# The closed-loop simulated operator of thesis ch. 2: a person steering the end effector along
# a path with the data glove (a HandMotionSource for SimGlove).
add_library(apprentice_sim_operator STATIC teleoperator.cc)
target_include_directories(apprentice_sim_operator PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_sim_operator PUBLIC apprentice_sim_glove apprentice_hal
  apprentice_proto_host apprentice_common Eigen3::Eigen)
apprentice_warnings(apprentice_sim_operator)
