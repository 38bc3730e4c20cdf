# Firmware: depends on hal/, nanopb and fixed-size Eigen only; built -fno-exceptions
# -fno-rtti with EIGEN_NO_MALLOC (cmake/Warnings.cmake: apprentice_firmware_flags).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/link/CMakeLists.txt)
  add_subdirectory(link)     # COBS, CRC-32, framing, nanopb envelope codec
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core/CMakeLists.txt)
  add_subdirectory(core)     # scheduler, servo, trajectories, IK, gripper, safety, store
endif()
