#!/bin/sh
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer (g++): configures
# the `asan` preset of CMakePresets.json into build-asan/, builds everything but the
# benchmarks, and runs ctest. Any sanitizer report fails the test it happens in
# (-fno-sanitize-recover, halt_on_error). See docs/sanitizers.md.
#   scripts/sanitize.sh [CTEST ARGS...]
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
launcher=""
command -v ccache >/dev/null 2>&1 && launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"
cmake --preset asan $launcher >/dev/null
cmake --build build-asan --parallel "$(nproc)"
cd build-asan
# intercept_strndup=0: Debian's libxkbcommon-x11 (under Qt, under OpenCV's highgui window of
# `apprentice teleop`) calls strndup on a buffer shorter than the length it gives, which ASan's
# strndup check reports; that library is not ours and is not instrumented.
ASAN_OPTIONS=halt_on_error=1:detect_leaks=0:strict_string_checks=1:intercept_strndup=0 \
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --output-on-failure --parallel "$(nproc)" --timeout 1800 "$@"
