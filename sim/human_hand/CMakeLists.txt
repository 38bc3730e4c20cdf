# The kinematic human grasp emulator: a person wearing the data glove performing Cutkosky grasps,
# and its output as glove recording files.
add_library(apprentice_sim_human_hand STATIC human_hand.cc grasp_style.cc glove_recording.cc)
target_include_directories(apprentice_sim_human_hand PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_sim_human_hand PUBLIC apprentice_sim_glove apprentice_hal apprentice_proto_host Eigen3::Eigen)
apprentice_warnings(apprentice_sim_human_hand)
