# The simulated board: world, monotonic firmware clock, the HAL devices it has, the flash
# store in a file, the firmware, the pacer and the sim endpoint's requests, in one class that
# apprentice-firmware and the tests build alike.
add_library(apprentice_sim_board STATIC simulated_board.cc sim_nv_store.cc pacer.cc sim_cameras.cc
  frame_stream.cc)
target_include_directories(apprentice_sim_board PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_sim_board PUBLIC apprentice_firmware apprentice_sim_robot
  apprentice_sim_glove apprentice_sim_operator apprentice_sim_person apprentice_sim_camera apprentice_sim_viewer apprentice_sim_link apprentice_hal
  apprentice_proto_host apprentice_common)
apprentice_warnings(apprentice_sim_board)
