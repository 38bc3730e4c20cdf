# The host's own arm kinematics and the wrist camera's calibration procedure: fast checks of
# the forward kinematics and of the flange poses the arm looks at the board from (no robot).
apprentice_test(robot_wrist_camera_tests SOURCES arm_kinematics_test.cc
  LIBS apprentice_robot LABELS robot)
