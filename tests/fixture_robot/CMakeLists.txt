# Teleoperation with the adaptive virtual fixture on the simulated robot, host side.
# Suites are named fixture_robot_* so `ctest -R fixture_robot` selects them.
apprentice_test(fixture_robot_scenario_test SOURCES scenario_test.cc LIBS apprentice_fixture_robot)
apprentice_test(fixture_robot_figures_test SOURCES figures_test.cc LIBS apprentice_fixture_robot)
# The CLI, end to end over the link (starts paced apprentice-firmware processes).
apprentice_test(fixture_robot_cli_test SOURCES cli_test.cc LIBS apprentice_fixture_robot)
# The firmware's per-sample fixture estimate against the host reference.
apprentice_test(fixture_robot_firmware_agreement_test SOURCES firmware_agreement_test.cc
  LIBS apprentice_fixture apprentice_firmware)
# fixture run and eval as library functions over the link (paced apprentice-firmware), their
# reports' figures and JSON keys (tests/cli/report_keys/).
apprentice_test(fixture_robot_report_test SOURCES report_test.cc
  LIBS apprentice_fixture_robot apprentice_report_output)
target_compile_definitions(fixture_robot_report_test PRIVATE APPRENTICE_SOURCE_DIR="${APPRENTICE_ROOT}")
if(TARGET apprentice-firmware)
  add_dependencies(fixture_robot_report_test apprentice-firmware)
endif()
