// A fuzz target over one of the host's file loaders: the input is written to a file and the
// loader reads it, as a command does with a path it was given. Bad bytes must be refused with
// apprentice::Error and nothing else: any other exception ends the process (std::terminate),
// which libFuzzer and the replay driver report as a crash with the input.
#pragma once
#include <stdint.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "common/error.h"

namespace apprentice::fuzz {

/// Writes data to this process's scratch file named with suffix (the loaders look at it) and
/// returns its path.
inline std::string inputFile(const uint8_t* data, size_t size, const char* suffix) {
  const std::string path = "/tmp/apprentice_fuzz_" + std::to_string(getpid()) + suffix;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace apprentice::fuzz

/// Defines the target: LOAD(path) is called on each input, written to a file ending in SUFFIX.
#define APPRENTICE_FILE_FUZZ_TARGET(SUFFIX, LOAD)                                   \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {          \
    const std::string path = apprentice::fuzz::inputFile(data, size, SUFFIX);        \
    try {                                                                            \
      LOAD(path);                                                                    \
    } catch (const apprentice::Error&) {                                             \
    }                                                                                \
    return 0;                                                                        \
  }
