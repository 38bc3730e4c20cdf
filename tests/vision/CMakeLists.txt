apprentice_test(vision_histogram_tests
  SOURCES descriptors_test.cc cluster_scheme_test.cc cooccurrence_histogram_test.cc detector_test.cc
    fast_search_test.cc
  LIBS apprentice_vision LABELS vision)
apprentice_test(vision_verification_tests
  SOURCES sift_verifier_test.cc object_model_test.cc image_io_test.cc tracking_test.cc
  LIBS apprentice_vision LABELS vision)
apprentice_test(vision_sim_camera_tests
  SOURCES sim_camera_test.cc vision_bench_test.cc
  LIBS apprentice_sim_camera apprentice_vision apprentice_synthetic_sources LABELS vision)
apprentice_test(vision_cli_tests
  SOURCES cli_test.cc
  LIBS apprentice_proto_host opencv_core opencv_imgcodecs opencv_imgproc LABELS vision)
if(TARGET apprentice)
  add_dependencies(vision_cli_tests apprentice)
endif()
apprentice_test(vision_calibration_tests
  SOURCES camera_calibration_test.cc
  LIBS apprentice_vision apprentice_sim_camera LABELS vision)
apprentice_test(vision_table_perception_tests
  SOURCES table_perception_test.cc
  LIBS apprentice_vision apprentice_sim_board LABELS vision)
# The full evaluation of table perception (not a test): perception_report --placements N
# --first-seed S prints per-placement errors and their median and 95th percentile.
add_executable(perception_report perception_report.cc)
target_link_libraries(perception_report PRIVATE apprentice_vision apprentice_sim_board)
target_include_directories(perception_report PRIVATE ${APPRENTICE_ROOT})
apprentice_warnings(perception_report)
