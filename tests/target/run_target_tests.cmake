# Configures (once), builds and tests the Cortex-M7 configuration at -Os in BINARY:
#   cmake -DSOURCE=<tree> -DBINARY=<dir> -DNANOPB=<nanopb source> -P run_target_tests.cmake
# scripts/build-target.sh does the same for -Os and -O2 and prints the sizes.
if(NOT EXISTS ${BINARY}/CMakeCache.txt)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BINARY}
      --toolchain ${SOURCE}/cmake/arm-none-eabi.cmake -DAPPRENTICE_TARGET_M7=ON
      -DCMAKE_BUILD_TYPE=MinSizeRel -DAPPRENTICE_NANOPB_SOURCE_DIR=${NANOPB}
    RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "configuring the Cortex-M7 build failed")
  endif()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BINARY} --parallel 2 RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the Cortex-M7 build failed")
endif()
execute_process(COMMAND ${CMAKE_CTEST_COMMAND} --test-dir ${BINARY} --output-on-failure -V
  RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the firmware's tests failed on the emulated Cortex-M7")
endif()
