// Fuzz target: the task documents of `task plan --task` and `task generalize`: a JSON document
// read as a task (host/task/task_model.h taskFromJson) and as labelled demonstrations
// (labelledSequencesFromJson); each must take the document or refuse it with apprentice::Error.
#include "common/error.h"
#include "common/files.h"
#include "host/task/task_model.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) {
  google::protobuf::Struct doc;
  apprentice::readJsonStruct(path, doc);
  try {
    apprentice::task::taskFromJson(doc, path);
  } catch (const apprentice::Error&) {
  }
  apprentice::task::labelledSequencesFromJson(doc, path);
}
APPRENTICE_FILE_FUZZ_TARGET(".json", load)
