// Fuzz target: a teaching script (host/teaching/teaching_script.h loadScript).
#include "host/teaching/teaching_script.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::teaching::loadScript(path); }
APPRENTICE_FILE_FUZZ_TARGET(".json", load)
