# Firmware + simulator together: in one process (lockstep) and as separate processes over
# real TCP and pty links (HIL-style).
apprentice_test(hil_firmware_on_sim_tests SOURCES firmware_on_sim_test.cc board_test.cc demonstration_test.cc
  live_glove_test.cc
  LIBS apprentice_firmware apprentice_sim_board apprentice_hal_fake)
apprentice_test(hil_process_tests SOURCES hil_process_test.cc LIBS apprentice_robot)
add_dependencies(hil_process_tests apprentice-firmware)

# The live glove's Python example (docs/sim.md) against apprentice-firmware.
add_test(NAME hil_glove_circle_example
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/glove_circle_test.sh $<TARGET_FILE:apprentice-firmware>
          ${APPRENTICE_ROOT}/scripts/glove_circle.py)

# apprentice-firmware --viewer in Simbody's visualizer under Xvfb, checked by a screenshot.
add_test(NAME hil_viewer_under_xvfb
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.sh $<TARGET_FILE:apprentice-firmware>
          ${APPRENTICE_ROOT}/sim/robot/scenes/tabletop.json ${CMAKE_CURRENT_BINARY_DIR}/viewer.png)
set_tests_properties(hil_viewer_under_xvfb PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_300})

# The authenticated link end to end: firmware, `apprentice status` and the Python peer of
# docs/link.md, with wrong, missing and unexpected keys.
add_test(NAME hil_link_authenticated
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_auth_test.sh $<TARGET_FILE:apprentice-firmware>
          $<TARGET_FILE:apprentice> ${APPRENTICE_ROOT}/scripts/link_auth_peer.py)
set_tests_properties(hil_link_authenticated PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_300})
