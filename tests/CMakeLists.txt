# GoogleTest suites, one folder per area, run by ctest.
# apprentice_test(NAME SOURCES a.cc b.cc LIBS lib1 lib2 [LABELS l] [LOCKS r]) builds one test
# executable and registers its tests with ctest (each TEST becomes a ctest test). Tests that
# hold the same lock never run at the same time (the robot runs with the camera: two at once
# starve a link's heartbeat on a 2-core machine and the firmware's watchdog stops the arm).
function(apprentice_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS;LOCKS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${APPRENTICE_ROOT})
  apprentice_warnings(${name})
  set(props ENVIRONMENT "APPRENTICE_BUILD_DIR=${CMAKE_BINARY_DIR}")
  if(T_LABELS)
    list(APPEND props LABELS "${T_LABELS}")
  endif()
  if(T_LOCKS)
    list(APPEND props RESOURCE_LOCK "${T_LOCKS}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()

foreach(area rules common wire learning link firmware sim task vision grasp fixture fixture_robot hil cli robot task_robot teaching operator teleop mapping home fuzz target)
  add_subdirectory(${area})
endforeach()
