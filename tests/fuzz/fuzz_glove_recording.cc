// Fuzz target: a glove recording file (host/grasp/recording.h readRecording, protobuf binary).
#include "host/grasp/recording.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::grasp::readRecording(path, false); }
APPRENTICE_FILE_FUZZ_TARGET(".pb", load)
