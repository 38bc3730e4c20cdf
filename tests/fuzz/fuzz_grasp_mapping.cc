// Fuzz target: a grasp mapping table (`grasp recognize --mapping`, host/grasp/grasp_mapping.h
// loadGraspMapping): human grasp to robot grasp.
#include "host/grasp/grasp_mapping.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::grasp::loadGraspMapping(path); }
APPRENTICE_FILE_FUZZ_TARGET(".json", load)
