#!/bin/sh
# The firmware for the Cortex-M7 (docs/target.md): installs Debian's cross tools and QEMU when
# missing, unpacks nanopb's runtime from Debian's nanopb source package, builds the
# Cortex-M7 configuration at -Os and -O2 into build-m7/Os and build-m7/O2, runs the
# firmware's tests on the emulated board (qemu-system-arm -M mps2-an500) and prints the sizes.
#   scripts/build-target.sh            everything
#   scripts/build-target.sh --no-test  builds and prints the sizes only
set -eu
cd "$(dirname "$0")/.."
run_tests=1
[ "${1:-}" = "--no-test" ] && run_tests=0
nanopb_version=0.4.7
out=build-m7
jobs=2  # at most two cores; the machines are shared

# ---- tools ---------------------------------------------------------------------------
need=""
for pkg in gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm \
    cmake ninja-build protobuf-compiler nanopb libeigen3-dev python3; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need="$need $pkg"
done
if [ -n "$need" ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $need >/dev/null
fi

# ---- nanopb's runtime: the three C files of Debian's source package -------------------
src="$out/nanopb-$nanopb_version"
if [ ! -f "$src/pb_decode.c" ]; then
  if ! grep -rqs "^Types:.*deb-src" /etc/apt/sources.list.d/ && ! grep -qs "^deb-src" /etc/apt/sources.list; then
    cat > /etc/apt/sources.list.d/debian-src.sources <<'SOURCES'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SOURCES
    apt-get update -qq
  fi
  tmp=$(mktemp -d)
  (cd "$tmp" && apt-get source --download-only -q nanopb >/dev/null 2>&1)
  orig=$(ls "$tmp"/nanopb_"$nanopb_version".orig.tar.* 2>/dev/null | head -n 1)
  if [ -z "$orig" ]; then
    echo "build-target: Debian's nanopb source is not version $nanopb_version (the generator is)" >&2
    exit 1
  fi
  mkdir -p "$out"
  tar xf "$orig" -C "$out"
  rm -rf "$tmp"
fi
grep -q "NANOPB_VERSION \"nanopb-$nanopb_version\"" "$src/pb.h" || {
  echo "build-target: $src is not nanopb $nanopb_version" >&2
  exit 1
}

# ---- build, test, sizes --------------------------------------------------------------
launcher=""
command -v ccache >/dev/null 2>&1 && launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache"
for opt in Os O2; do
  dir="$out/$opt"
  cmake --no-warn-unused-cli -S . -B "$dir" -G Ninja --toolchain cmake/arm-none-eabi.cmake -DAPPRENTICE_TARGET_M7=ON \
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-$opt -DNDEBUG" \
    "-DCMAKE_C_FLAGS_RELEASE=-$opt -DNDEBUG" "-DAPPRENTICE_NANOPB_SOURCE_DIR=$PWD/$src" \
    $launcher >/dev/null
  cmake --build "$dir" --parallel $jobs >/dev/null
  if [ "$run_tests" = 1 ]; then
    if ! ctest --test-dir "$dir" --output-on-failure -V >"$dir/ctest.log" 2>&1; then
      cat "$dir/ctest.log"
      echo "build-target: the tests failed at -$opt" >&2
      exit 1
    fi
    echo "== -$opt: the tests on the emulated Cortex-M7 (full output: $dir/ctest.log)"
    grep -E "instructions|passed, |FAIL|firmware Hello" "$dir/ctest.log" | sed 's/^[0-9]*: //' || true
  fi
done

for opt in Os O2; do
  dir="$out/$opt"
  echo "== -$opt: the firmware libraries (Thumb-2)"
  arm-none-eabi-size -t "$dir/firmware/core/libapprentice_firmware.a" "$dir/firmware/link/libapprentice_fw_link.a" \
    "$dir/wire/libapprentice_wire.a" "$dir/proto/libapprentice_proto_nanopb.a" \
    "$dir/libapprentice_nanopb_runtime.a" | tail -n 1
  echo "== -$opt: the image firmware/boards/mps2_an500/apprentice-m7.elf"
  elf="$dir/firmware/boards/mps2_an500/apprentice-m7.elf"
  arm-none-eabi-size "$elf"
  arm-none-eabi-size -A "$elf" | awk '
    $1 == ".text" || $1 == ".ARM.exidx" { flash += $2 }
    $1 == ".data" { flash += $2; ram += $2 }
    $1 == ".bss" { ram += $2 }
    $1 == ".extmem" { ext = $2 }
    END { printf "flash %d B of 524288 (%.1f %%), RAM %d B of 131072 (%.1f %%) + 16384 B stack; external store %d B\n",
                 flash, 100 * flash / 524288, ram, 100 * ram / 131072, ext }'
done
