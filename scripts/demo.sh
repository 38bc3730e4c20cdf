#!/bin/sh
# Installs what is needed, builds, and runs the demo on the simulated robot.
set -eu
cd "$(dirname "$0")/.."
./scripts/build.sh
exec ./build/bin/apprentice demo "$@"
