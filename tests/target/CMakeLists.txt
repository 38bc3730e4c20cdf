# The firmware's control-cycle and fixture-step tests on an emulated Cortex-M7 (docs/target.md).
# In the Cortex-M7 configuration: the test image and its ctest entry under QEMU. In the host
# build: one ctest entry, firmware_target_m7, that configures, builds and runs that
# configuration, present only where the cross tools, QEMU and nanopb's source are (as
# scripts/build-target.sh leaves them).
if(APPRENTICE_TARGET_M7)
  add_executable(firmware_target_tests target_tests.cc semihost.cc)
  target_link_libraries(firmware_target_tests PRIVATE apprentice_board_mps2 apprentice_firmware
    apprentice_hal_fake)
  target_include_directories(firmware_target_tests PRIVATE ${APPRENTICE_ROOT})
  string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
  string(STRIP "${CMAKE_CXX_FLAGS_${build_type}}" opt_flags)
  target_compile_definitions(firmware_target_tests PRIVATE "APPRENTICE_TARGET_BUILD=\"${opt_flags}\"")
  apprentice_warnings(firmware_target_tests)
  apprentice_firmware_flags(firmware_target_tests)
  apprentice_m7_image(firmware_target_tests ${APPRENTICE_ROOT}/firmware/boards/mps2_an500/mps2_an500.ld nosys)

  # Both images link newlib-nano, and neither may pull in its allocator.
  find_program(APPRENTICE_ARM_NM arm-none-eabi-nm REQUIRED)
  add_test(NAME firmware_image_no_heap
    COMMAND ${CMAKE_COMMAND} -DNM=${APPRENTICE_ARM_NM}
      "-DIMAGES=$<TARGET_FILE:apprentice-m7>;$<TARGET_FILE:firmware_target_tests>"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_image_no_heap.cmake)

  find_program(APPRENTICE_QEMU_ARM qemu-system-arm)
  if(APPRENTICE_QEMU_ARM)
    # -icount shift=0: the virtual clock advances 1 ns per instruction, so the board's 25 MHz
    # SysTick counts instructions (40 per count). The exit code is the number of failed tests.
    add_test(NAME firmware_target_qemu
      COMMAND ${APPRENTICE_QEMU_ARM} -M mps2-an500 -cpu cortex-m7 -nographic -monitor none
        -serial none -icount shift=0 -semihosting-config enable=on,target=native
        -kernel $<TARGET_FILE:firmware_target_tests>)
    set_tests_properties(firmware_target_qemu PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_600})
    # The firmware image itself: a Hello on its UART is answered.
    find_package(Python3 COMPONENTS Interpreter)
    if(Python3_Interpreter_FOUND)
      add_test(NAME firmware_image_hello_qemu
        COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/image_hello.py ${APPRENTICE_QEMU_ARM}
          $<TARGET_FILE:apprentice-m7> ${CMAKE_BINARY_DIR}/proto/gen/common/proto/schema_hash.h)
      set_tests_properties(firmware_image_hello_qemu PROPERTIES TIMEOUT 60)
    endif()
  endif()
else()
  find_program(APPRENTICE_ARM_GXX arm-none-eabi-g++)
  find_program(APPRENTICE_QEMU_ARM qemu-system-arm)
  set(APPRENTICE_NANOPB_SOURCE_DIR ${APPRENTICE_ROOT}/build-m7/nanopb-0.4.7 CACHE PATH
    "nanopb 0.4.7 source tree for the Cortex-M7 build (scripts/build-target.sh unpacks Debian's)")
  if(APPRENTICE_ARM_GXX AND APPRENTICE_QEMU_ARM AND EXISTS ${APPRENTICE_NANOPB_SOURCE_DIR}/pb_decode.c)
    add_test(NAME firmware_target_m7
      COMMAND ${CMAKE_COMMAND} -DSOURCE=${APPRENTICE_ROOT} -DBINARY=${CMAKE_BINARY_DIR}/target-m7
        -DNANOPB=${APPRENTICE_NANOPB_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_target_tests.cmake)
    set_tests_properties(firmware_target_m7 PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_1200} LABELS target)
  endif()
endif()
