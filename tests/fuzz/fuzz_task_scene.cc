// Fuzz target: a task scene file (host/task/scene.h loadScene).
#include "host/task/scene.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::task::loadScene(path); }
APPRENTICE_FILE_FUZZ_TARGET(".json", load)
