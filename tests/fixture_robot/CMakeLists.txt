# Teleoperation with the adaptive virtual fixture on the simulated robot (issue 3, host side).
# Suites are named fixture_robot_* so `ctest -R fixture_robot` selects them.
apprentice_test(fixture_robot_scenario_test SOURCES scenario_test.cc LIBS apprentice_fixture_robot)
apprentice_test(fixture_robot_figures_test SOURCES figures_test.cc LIBS apprentice_fixture_robot)
# The CLI, end to end over the link (starts paced apprentice-firmware processes).
apprentice_test(fixture_robot_cli_test SOURCES cli_test.cc LIBS apprentice_fixture_robot)
# The firmware's per-sample fixture estimate against the host reference.
apprentice_test(fixture_robot_firmware_agreement_test SOURCES firmware_agreement_test.cc
  LIBS apprentice_fixture apprentice_firmware)
