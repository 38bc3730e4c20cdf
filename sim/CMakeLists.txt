# The simulator: Simbody world and HAL backend (robot/), link transports (link/), the human
# glove/grasp emulator (human_hand/), the camera renderer (camera/), the teleoperating person
# (operator/), and apprentice-firmware (firmware_main/).
foreach(part robot link human_hand camera operator firmware_main)
  add_subdirectory(${part})
endforeach()
