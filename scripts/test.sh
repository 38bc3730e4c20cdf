#!/bin/sh
# Installs what is needed, builds everything and runs the whole test suite with ctest.
set -eu
cd "$(dirname "$0")/.."
./scripts/build.sh
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 600
