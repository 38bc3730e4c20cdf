# Like apprentice_test(), but every test is registered as learning_tests.<Suite>.<Test> so that
# `ctest -R learning_` selects this area's tests.
add_executable(learning_tests hmm_test.cc codebook_test.cc)
target_link_libraries(learning_tests PRIVATE apprentice_learning
  GTest::gtest GTest::gmock GTest::gtest_main)
target_include_directories(learning_tests PRIVATE ${APPRENTICE_ROOT})
apprentice_warnings(learning_tests)
gtest_discover_tests(learning_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "learning_tests."
  PROPERTIES ENVIRONMENT "APPRENTICE_BUILD_DIR=${CMAKE_BINARY_DIR}")
