# The simulated person who demonstrates a task (thesis ch. 5): their gloved hand reaches,
# grasps, carries and puts down the scene's objects following a script (a HandMotionSource
# for SimGlove that also tells the board which object the hand holds and where), and the
# hand's solids for the cameras.
add_library(apprentice_sim_person STATIC demonstrating_person.cc hand_parts.cc)
target_include_directories(apprentice_sim_person PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_sim_person PUBLIC apprentice_sim_human_hand apprentice_sim_glove
  apprentice_sim_robot apprentice_hal apprentice_proto_host apprentice_common Eigen3::Eigen)
apprentice_warnings(apprentice_sim_person)
