// Fuzz target: a learned object model (host/vision/object_model.h loadObject).
#include "host/vision/object_model.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::vision::loadObject(path); }
APPRENTICE_FILE_FUZZ_TARGET(".pb", load)
