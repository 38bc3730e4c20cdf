apprentice_test(firmware_tests
  SOURCES arm_model_test.cc trajectory_test.cc store_test.cc firmware_test.cc
  LIBS apprentice_firmware apprentice_hal_fake)
