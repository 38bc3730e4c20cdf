# Teleoperation with adaptive virtual fixtures on the (simulated) robot, host side: one
# teleoperation run over the link with the simulated operator, run figures, the fig. 2.8
# plot, and the three-experiment evaluation.
add_library(apprentice_fixture_robot STATIC
  run_figures.cc teleop_session.cc run_plot.cc fixture_evaluation.cc fixture_experiment.cc
  operator_family.cc teleop_setup.cc)
target_include_directories(apprentice_fixture_robot PUBLIC ${APPRENTICE_ROOT})
target_link_libraries(apprentice_fixture_robot PUBLIC apprentice_fixture apprentice_robot apprentice_host_common
  apprentice_link_host apprentice_common apprentice_proto_host opencv_core opencv_imgproc
  opencv_imgcodecs Eigen3::Eigen Threads::Threads)
apprentice_warnings(apprentice_fixture_robot)
