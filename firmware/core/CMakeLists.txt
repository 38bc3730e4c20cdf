# The firmware core: one library with everything that runs on the board. Its storage is
# static or its caller's; tests/firmware proves it references no allocator or exception
# symbol (nm -u) and counts heap use across control cycles.
add_library(apprentice_firmware STATIC
  arm_model.cc ik.cc trajectory.cc servo.cc gripper_control.cc scheduler.cc
  dual_slot_store.cc params.cc virtual_fixture.cc
  link_session.cc arm_io.cc safety.cc motion_supervisor.cc jaw_gripper.cc teleoperation.cc hand_kalman.cc
  model_upload.cc firmware.cc board_storage.cc grasp_map_net.cc)
target_include_directories(apprentice_firmware PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_firmware PUBLIC apprentice_fw_link apprentice_wire apprentice_hal
  apprentice_proto_nanopb apprentice_schema Eigen3::Eigen)
apprentice_warnings(apprentice_firmware)
apprentice_firmware_flags(apprentice_firmware)
