apprentice_test(cli_tests SOURCES cli_test.cc teach_cli_test.cc LIBS apprentice_common apprentice_proto_host opencv_core opencv_imgcodecs opencv_imgproc)
target_compile_definitions(cli_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
add_dependencies(cli_tests apprentice apprentice-firmware)

# The reports' JSON keys and the printing rules (report_keys.h is shared with the areas'
# tests that check their slow experiments' keys).
apprentice_test(cli_report_tests SOURCES report_keys_test.cc LIBS apprentice_report_output)
target_compile_definitions(cli_report_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
add_dependencies(cli_report_tests apprentice)

# camera calibrate --camera wrist on the simulated robot (the arm moves the camera: the lock of
# the tests that run the robot with a camera).
apprentice_test(camera_cli_tests SOURCES camera_cli_test.cc LIBS apprentice_common apprentice_proto_host
  LABELS sim LOCKS robot_with_camera)
add_dependencies(camera_cli_tests apprentice apprentice-firmware)

# `grasp quality` on the example contacts files and on bad input (ctest names GraspQualityCli.*).
apprentice_test(grasp_quality_cli_tests SOURCES grasp_quality_cli_test.cc LIBS apprentice_common apprentice_proto_host)
target_compile_definitions(grasp_quality_cli_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
add_dependencies(grasp_quality_cli_tests apprentice)

# `grasp map train|eval` (thesis 4.1.2-4.1.4) on a quickly trained model and on bad input
# (ctest names GraspMapCli.*).
apprentice_test(grasp_map_cli_tests SOURCES grasp_map_cli_test.cc LIBS apprentice_common apprentice_proto_host)
target_compile_definitions(grasp_map_cli_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
add_dependencies(grasp_map_cli_tests apprentice)

# map follow (the simulated tour, seconds of CPU) and map show with its plot (ctest names MapCli.*).
apprentice_test(map_cli_tests SOURCES map_cli_test.cc LIBS apprentice_common apprentice_proto_host
  opencv_core opencv_imgcodecs)
target_compile_definitions(map_cli_tests PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
add_dependencies(map_cli_tests apprentice)
