# Firmware + simulator together: in one process (lockstep) and as separate processes over
# real TCP and pty links (HIL-style).
apprentice_test(hil_firmware_on_sim_tests SOURCES firmware_on_sim_test.cc board_test.cc demonstration_test.cc
  LIBS apprentice_firmware apprentice_sim_board apprentice_hal_fake)
apprentice_test(hil_process_tests SOURCES hil_process_test.cc LIBS apprentice_robot)
add_dependencies(hil_process_tests apprentice-firmware)
