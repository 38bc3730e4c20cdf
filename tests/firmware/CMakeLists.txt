apprentice_test(firmware_tests
  SOURCES arm_model_test.cc trajectory_test.cc store_test.cc firmware_test.cc virtual_fixture_test.cc
    hand_tracker_test.cc hand_kalman_test.cc link_session_test.cc link_auth_session_test.cc safety_test.cc motion_supervisor_test.cc
    jaw_gripper_test.cc teleoperation_test.cc model_upload_test.cc
  LIBS apprentice_firmware apprentice_hal_fake)
apprentice_test(firmware_alloc_tests SOURCES alloc_test.cc LIBS apprentice_firmware apprentice_hal_fake)

# nm -u on the firmware libraries: no allocator or exception symbol at all.
add_test(NAME firmware_no_heap_symbols
  COMMAND ${CMAKE_COMMAND}
    "-DLIBS=$<TARGET_FILE:apprentice_firmware>;$<TARGET_FILE:apprentice_fw_link>;$<TARGET_FILE:apprentice_wire>;$<TARGET_FILE:apprentice_proto_nanopb>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_heap.cmake)

if(APPRENTICE_BUILD_BENCHMARKS)
  add_executable(firmware_bench control_cycle_bench.cc)
  target_link_libraries(firmware_bench PRIVATE apprentice_firmware apprentice_hal_fake
    benchmark::benchmark)
  apprentice_warnings(firmware_bench)
endif()

if(NOT APPRENTICE_SANITIZERS)
# .text and .data + .bss of the firmware objects against a Cortex-M7-class budget.
add_test(NAME firmware_footprint
  COMMAND ${CMAKE_COMMAND}
    "-DLIBS=$<TARGET_FILE:apprentice_firmware>;$<TARGET_FILE:apprentice_fw_link>;$<TARGET_FILE:apprentice_wire>;$<TARGET_FILE:apprentice_proto_nanopb>;$<TARGET_FILE:nanopb::protobuf-nanopb-static>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_footprint.cmake)
endif()
