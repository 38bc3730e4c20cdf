// Fuzz target: a fixture model file on the host (host/fixture/fixture_model.h loadFixtureModel).
#include "host/fixture/fixture_model.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::fixture::loadFixtureModel(path); }
APPRENTICE_FILE_FUZZ_TARGET(".pb", load)
