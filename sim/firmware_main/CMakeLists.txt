# apprentice-firmware: the simulated board (firmware core + Simbody backend), the firmware
# "flashed" into the simulator.
add_executable(apprentice-firmware main.cc)
target_link_libraries(apprentice-firmware PRIVATE apprentice_sim_board apprentice_sim_link
  apprentice_common CLI11::CLI11)
apprentice_warnings(apprentice-firmware)
set_target_properties(apprentice-firmware PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Simbody's visualizer helper, looked for beside the executable under the name a Simbody built
# without NDEBUG (Debian's) asks for.
find_program(SIMBODY_VISUALIZER simbody-visualizer PATHS /usr/lib/x86_64-linux-gnu/simbody/libexec
  /usr/lib/simbody/libexec /usr/libexec/simbody NO_DEFAULT_PATH)
if(SIMBODY_VISUALIZER)
  add_custom_command(TARGET apprentice-firmware POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E create_symlink ${SIMBODY_VISUALIZER} ${CMAKE_BINARY_DIR}/bin/simbody-visualizer_d)
endif()
