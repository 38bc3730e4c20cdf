#!/bin/sh
# Installs what is needed, builds everything and runs the whole test suite with ctest, then the
# Cortex-M7 build with its tests under QEMU (scripts/build-target.sh).
set -eu
cd "$(dirname "$0")/.."
./scripts/build.sh
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 600
# The firmware built for the Cortex-M7 and its tests on the emulated board (docs/target.md).
cd ..
./scripts/build-target.sh
