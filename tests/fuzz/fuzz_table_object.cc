// Fuzz target: a taught table object (`teach objects` writes NAME.table.pb; `perceive` reads it),
// host/vision/table_object.h loadTableObject.
#include "host/vision/table_object.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::vision::loadTableObject(path); }
APPRENTICE_FILE_FUZZ_TARGET(".pb", load)
