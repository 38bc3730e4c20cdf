#!/bin/sh
# Installs what is needed, builds what the demo runs (the apprentice CLI and the simulated
# firmware, not the tests), and runs the demo on the simulated robot.
set -eu
cd "$(dirname "$0")/.."
./scripts/build.sh apprentice apprentice-firmware
exec ./build/bin/apprentice demo "$@"
