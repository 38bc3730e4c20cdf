#!/bin/sh
# Coverage-guided fuzzing with libFuzzer under ASan and UBSan (Debian's clang 14): builds the
# fuzz targets of tests/fuzz in build-fuzz/ and runs each for SECONDS (default 60) from the
# repository's seed corpus, new inputs into build-fuzz/tests/fuzz/new_<target>/ (never into
# the repository). Prints each target's executions, coverage and corpus size; a crash stops
# with the input that caused it (crash-*) in build-fuzz/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]     targets: the link's (frame_decoder link_envelope
#     link_auth firmware_link fixture_model model_upload scenario_json) and the file loaders' (task_observations
#     task_scene task_document glove_recording grasp_contacts grasp_mapping grasp_recognizer
#     fixture_model_file fixture_run teaching_script camera_calibration vision_object image
#     table_object sim_scene operator_options grasp_map_network) and the sim endpoint's (sim_requests); all by default
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-60}
[ "$#" -gt 0 ] && shift
link_targets="frame_decoder link_envelope firmware_link link_auth fixture_model model_upload scenario_json"
file_targets="task_observations task_scene task_document glove_recording grasp_contacts grasp_mapping
  grasp_recognizer fixture_model_file fixture_run teaching_script camera_calibration vision_object image
  table_object sim_scene operator_options grasp_map_network sim_requests"
targets=${*:-$link_targets $file_targets}
command -v clang++-14 >/dev/null && [ -f /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a ] ||
  apt-get install -y clang-14 libfuzzer-14-dev >/dev/null
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -g"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_CXX_COMPILER=clang++-14 "-DCMAKE_C_FLAGS=$flags" "-DCMAKE_CXX_FLAGS=$flags" \
  "-DCMAKE_CXX_FLAGS_RELEASE=-O1" "-DCMAKE_C_FLAGS_RELEASE=-O1" -DAPPRENTICE_LIBFUZZER=ON >/dev/null
cmake --build build-fuzz --parallel "$(nproc)" --target $(for t in $targets; do printf "fuzz_%s " "$t"; done)
for t in $targets; do
  mkdir -p "build-fuzz/tests/fuzz/new_$t"
  echo "== $t, $seconds s"
  (cd build-fuzz && ASAN_OPTIONS=detect_leaks=0 "tests/fuzz/fuzz_$t" -max_total_time="$seconds" -seed=1 \
     -print_final_stats=1 "tests/fuzz/new_$t" "../tests/fuzz/corpus/$t" 2>&1) |
    grep -E "DONE|stat::number_of_executed_units|stat::peak_rss|==[0-9]+==ERROR|ERROR: libFuzzer|SUMMARY|Test unit written" || true
done
