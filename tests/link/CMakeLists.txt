# Link tests: the firmware endpoint (link_fw_tests), sim transports and the host client
# (link_host_tests).
apprentice_test(link_fw_tests
  SOURCES endpoint_test.cc
  LIBS apprentice_fw_link apprentice_hal_fake)
apprentice_test(link_host_tests
  SOURCES url_test.cc transport_test.cc link_client_test.cc sim_endpoint_test.cc faulty_link_test.cc
  LIBS apprentice_link_host apprentice_sim_board apprentice_sim_link apprentice_fw_link apprentice_hal_fake)
if(APPRENTICE_BUILD_BENCHMARKS)
  add_executable(link_bench link_bench.cc)
  target_link_libraries(link_bench PRIVATE apprentice_link_host apprentice_sim_link
    apprentice_fw_link apprentice_hal_fake benchmark::benchmark)
  target_include_directories(link_bench PRIVATE ${APPRENTICE_ROOT})
  apprentice_warnings(link_bench)
endif()
# The link's measurement tools: executables run against a running firmware (by hand, or by a
# test script below).
function(link_tool name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE apprentice_link_host CLI11::CLI11 ${ARGN})
  target_include_directories(${name} PRIVATE ${APPRENTICE_ROOT})
  apprentice_warnings(${name})
endfunction()
# Hello round trips and 1 kHz telemetry loss: the README's link figures.
link_tool(link_soak apprentice_report_output)
# A scripted session of commands for the figures of a link with faults (not a test by itself;
# link_faults_test.sh runs it against apprentice-firmware --link-faults).
link_tool(link_faults_session)
add_test(NAME link_faults_one_percent_loss
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_faults_test.sh $<TARGET_FILE:apprentice-firmware>
          $<TARGET_FILE:link_faults_session>)
set_tests_properties(link_faults_one_percent_loss PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_300})
# The same session on a serial line: the firmware's end a new pty, the host opens its device.
add_test(NAME link_faults_one_percent_loss_pty
  COMMAND ${CMAKE_COMMAND} -E env LINK_SPEC=serial:pty
          ${CMAKE_CURRENT_SOURCE_DIR}/link_faults_test.sh $<TARGET_FILE:apprentice-firmware>
          $<TARGET_FILE:link_faults_session>)
set_tests_properties(link_faults_one_percent_loss_pty PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_300})
# Every kind of fault at once: loss, bit flips, duplicated bytes, bursts of 20 lost bytes and
# 20 ms of delay each way.
add_test(NAME link_faults_mixed
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_faults_test.sh $<TARGET_FILE:apprentice-firmware>
          $<TARGET_FILE:link_faults_session>
          loss=0.002,flip=0.002,dup=0.002,burst=0.0005,burst_bytes=20,delay_s=0.02,seed=3)
set_tests_properties(link_faults_mixed PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_300})
# The arm's stop when its link stalls (link_stall_test.sh runs it against --link-faults stall).
link_tool(link_stall_report)
add_test(NAME link_stall_stops_the_arm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_stall_test.sh $<TARGET_FILE:apprentice-firmware>
          $<TARGET_FILE:link_stall_report>)
set_tests_properties(link_stall_stops_the_arm PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_300})
# The soak: mixed work for a long time, checked for drift (link_mixed_soak_test.sh: a few
# minutes in ctest; an hour for the README's figure). The watchdog is 1 s there: at 5x its
# 250 ms would be 50 ms of wall time on a machine running other tests.
link_tool(link_mixed_soak)
add_test(NAME link_mixed_soak_three_minutes
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_mixed_soak_test.sh $<TARGET_FILE:apprentice-firmware>
          $<TARGET_FILE:link_mixed_soak> 180 30 5 --watchdog-ms 1000)
set_tests_properties(link_mixed_soak_three_minutes PROPERTIES TIMEOUT ${APPRENTICE_TIMEOUT_600})
