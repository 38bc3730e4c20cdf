# Teleoperation by a person at the keyboard and mouse: the hand the person's input moves
# (window-independent), what the window draws over the scene camera's image, and the run
# itself (OpenCV highgui window, live glove poses, the recording as a FixtureRun), and the
# scene camera placed to watch a scenario's path.
add_library(apprentice_teleop STATIC hand_input.cc teleop_view.cc path_camera.cc person_teleop.cc)
target_include_directories(apprentice_teleop PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_teleop PUBLIC apprentice_fixture_robot apprentice_fixture apprentice_robot
  apprentice_vision apprentice_link_host apprentice_common apprentice_proto_host opencv_core opencv_imgproc
  opencv_calib3d opencv_highgui Eigen3::Eigen Threads::Threads)
apprentice_warnings(apprentice_teleop)
