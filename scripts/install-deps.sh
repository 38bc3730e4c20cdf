#!/bin/sh
# Installs the Debian 12 packages Apprentice needs to build, test and run.
# Idempotent: apt-get skips what is already installed. apt only, nothing downloaded otherwise.
set -eu
PACKAGES="build-essential cmake pkg-config ninja-build
  libeigen3-dev libsimbody-dev libqhull-dev
  libopencv-dev opencv-doc
  protobuf-compiler libprotobuf-dev nanopb libnanopb-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  libcli11-dev binutils python3 python3-protobuf
  xvfb xauth xdotool imagemagick"
missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $missing
fi
