#!/bin/sh
# Configures and builds Apprentice into build/ (Release-with-debug-info, Ninja, all cores).
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build --parallel "$(nproc)"
