// Fuzz target: an image through the vision loader (host/vision/image_io.h readImage: OpenCV's
// decoders behind the project's size limits).
#include "host/vision/image_io.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::vision::readImage(path); }
APPRENTICE_FILE_FUZZ_TARGET(".png", load)
