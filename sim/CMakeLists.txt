# The simulator: the Simbody world with the arm and gripper (robot/), the data glove (glove/),
# link transports and the sim endpoint (link/), the human grasp emulator (human_hand/), the
# camera renderer (camera/), the teleoperating person (operator/), the demonstrating person
# (person/), the service robot's home with its base, laser and guide (home/), the viewer in
# Simbody's visualizer (viewer/), the board that assembles them with the firmware (board/), and
# apprentice-firmware (firmware_main/).
foreach(part robot glove link human_hand camera operator person home viewer board firmware_main)
  add_subdirectory(${part})
endforeach()
