// Fuzz target: a grasp's contacts file (host/grasp/grasp_quality.h readGraspContacts), and the
// quality of what it accepts: the hull code must not crash on any accepted grasp either.
#include "host/grasp/grasp_quality.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) {
  const apprentice::grasp::GraspContacts g = apprentice::grasp::readGraspContacts(path);
  if (g.contacts.size() <= 8) apprentice::grasp::graspQuality(g, {});
}
APPRENTICE_FILE_FUZZ_TARGET(".json", load)
