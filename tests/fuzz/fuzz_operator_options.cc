// Fuzz target: a simulated operator's options file (`--operator FILE.json` of the fixture
// commands): protobuf JSON, then the ranges the simulated operator checks
// (sim/operator/teleoperator.h TeleoperatorOptions::fromProto).
#include "common/files.h"
#include "sim/operator/teleoperator.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) {
  apprentice::sim::OperatorOptions proto;
  apprentice::readJsonFile(path, proto);
  apprentice::sim::TeleoperatorOptions::fromProto(proto);
}
APPRENTICE_FILE_FUZZ_TARGET(".json", load)
