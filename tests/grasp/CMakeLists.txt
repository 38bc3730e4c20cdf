# Like apprentice_test(), but every test is registered as grasp_tests.<Suite>.<Test> so that
# `ctest -R grasp_` selects this area's tests.
add_executable(grasp_tests
  features_test.cc recording_test.cc mapping_test.cc human_hand_test.cc
  recognizer_test.cc evaluation_test.cc segmentation_test.cc intention_test.cc grasp_eval_test.cc
  handling_segmentation_test.cc styled_users_test.cc time_stamps_test.cc grasp_quality_test.cc
  convex_hull_test.cc)
target_link_libraries(grasp_tests PRIVATE apprentice_grasp apprentice_sim_human_hand apprentice_sim_person
  apprentice_synthetic_sources GTest::gtest GTest::gmock GTest::gtest_main)
target_include_directories(grasp_tests PRIVATE ${APPRENTICE_ROOT})
apprentice_warnings(grasp_tests)
gtest_discover_tests(grasp_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "grasp_tests."
  PROPERTIES ENVIRONMENT "APPRENTICE_BUILD_DIR=${CMAKE_BINARY_DIR}")

# `grasp recognize --link` as a process against apprentice-firmware playing emulated grasps
# on its glove (ctest names grasp_link_tests.*).
add_executable(grasp_link_tests link_recognize_test.cc)
target_link_libraries(grasp_link_tests PRIVATE apprentice_grasp apprentice_sim_human_hand
  apprentice_robot apprentice_link_host GTest::gtest GTest::gtest_main)
target_include_directories(grasp_link_tests PRIVATE ${APPRENTICE_ROOT})
apprentice_warnings(grasp_link_tests)
add_dependencies(grasp_link_tests apprentice apprentice-firmware)
gtest_discover_tests(grasp_link_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "grasp_link_tests."
  PROPERTIES ENVIRONMENT "APPRENTICE_BUILD_DIR=${CMAKE_BINARY_DIR}")

# Google Benchmark of one grasp quality call (not registered with ctest).
if(APPRENTICE_BUILD_BENCHMARKS)
  add_executable(grasp_quality_benchmark grasp_quality_benchmark.cc)
  target_link_libraries(grasp_quality_benchmark PRIVATE apprentice_grasp benchmark::benchmark)
  target_include_directories(grasp_quality_benchmark PRIVATE ${APPRENTICE_ROOT})
  apprentice_warnings(grasp_quality_benchmark)
endif()

# The neural grasp mapping (thesis 4.1.2-4.1.4): the robot hands' kinematics, the training pairs,
# the network, and the firmware's forward pass against OpenCV's (ctest names grasp_map_tests.*).
add_executable(grasp_map_tests robot_hand_kinematics_test.cc neural_grasp_map_test.cc)
target_link_libraries(grasp_map_tests PRIVATE apprentice_grasp apprentice_synthetic_sources apprentice_firmware
  GTest::gtest GTest::gtest_main)
target_include_directories(grasp_map_tests PRIVATE ${APPRENTICE_ROOT})
apprentice_warnings(grasp_map_tests)
gtest_discover_tests(grasp_map_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "grasp_map_tests."
  PROPERTIES ENVIRONMENT "APPRENTICE_BUILD_DIR=${CMAKE_BINARY_DIR}")
