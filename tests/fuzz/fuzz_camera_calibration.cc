// Fuzz target: a camera calibration file (host/vision/camera_calibration.h loadCalibration).
#include "host/vision/camera_calibration.h"
#include "tests/fuzz/file_target.h"

static void load(const std::string& path) { apprentice::vision::loadCalibration(path); }
APPRENTICE_FILE_FUZZ_TARGET(".json", load)
