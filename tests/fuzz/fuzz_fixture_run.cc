// Fuzz target: a recorded teleoperation run (host/fixture_robot/run_figures.h loadFixtureRun).
#include "host/fixture_robot/run_figures.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::fixture_robot::loadFixtureRun(path); }
APPRENTICE_FILE_FUZZ_TARGET(".pb", load)
