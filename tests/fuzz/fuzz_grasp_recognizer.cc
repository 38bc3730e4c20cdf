// Fuzz target: a grasp recognizer model (`grasp recognize --model`, from `grasp train`): the
// protobuf file, then host/grasp's recognizerFromProto, which checks what the model holds.
#include "common/files.h"
#include "host/grasp/recognizer.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) {
  apprentice::grasp::GraspRecognizerModel model;
  apprentice::readProtoFile(path, model);
  apprentice::grasp::recognizerFromProto(model, path);
}
APPRENTICE_FILE_FUZZ_TARGET(".pb", load)
