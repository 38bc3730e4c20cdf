// Fuzz target: a demonstrations (observations) file of `task learn`, host/task/state_generation.h.
#include "common/files.h"
#include "host/task/state_generation.h"
#include "proto/task.pb.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) {
  apprentice::task::DemonstrationSet spec;
  apprentice::readJsonFile(path, spec);
  apprentice::task::demonstrationsFromSpec(spec, path);
}
APPRENTICE_FILE_FUZZ_TARGET(".json", load)
