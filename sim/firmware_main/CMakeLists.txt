# apprentice-firmware: the simulated board (firmware core + Simbody backend), the firmware
# "flashed" into the simulator.
add_executable(apprentice-firmware main.cc)
target_link_libraries(apprentice-firmware PRIVATE apprentice_sim_board apprentice_sim_link
  apprentice_common CLI11::CLI11)
apprentice_warnings(apprentice-firmware)
set_target_properties(apprentice-firmware PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
