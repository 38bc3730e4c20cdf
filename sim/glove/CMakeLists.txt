# The simulated data glove: hand motion sources (recorded keyframes, the built-in motion), the
# 30 Hz glove with sensor noise, a hand driven live from outside, and its samples in the
# schema's shape. No Simbody.
add_library(apprentice_sim_glove STATIC hand_motion.cc sim_glove.cc glove_samples.cc live_hand.cc)
target_include_directories(apprentice_sim_glove PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_sim_glove PUBLIC apprentice_hal apprentice_proto_host Eigen3::Eigen
  apprentice_common)
apprentice_warnings(apprentice_sim_glove)
