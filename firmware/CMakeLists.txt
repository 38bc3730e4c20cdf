# Firmware: depends on hal/, wire/, nanopb and fixed-size Eigen only; built -fno-exceptions
# -fno-rtti with EIGEN_NO_MALLOC (cmake/Warnings.cmake: apprentice_firmware_flags).
add_subdirectory(link)     # the nanopb Envelope endpoint over a hal::ByteLink
add_subdirectory(core)     # scheduler, servo, trajectories, IK, gripper, safety, store
if(APPRENTICE_TARGET_M7)
  add_subdirectory(boards/mps2_an500)  # the Cortex-M7 image: startup, memory map, board HAL
endif()
