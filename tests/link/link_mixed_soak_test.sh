#!/bin/sh
# The soak against apprentice-firmware at --speedup 5: link_mixed_soak for SECONDS of wall time
# in windows of WINDOW seconds must find memory, counters and latency flat. Further arguments
# go to link_mixed_soak (e.g. --watchdog-ms 5000 for SPEEDUP 0, an unpaced firmware).
#   link_mixed_soak_test.sh FIRMWARE SOAK SECONDS WINDOW [SPEEDUP [ARGS...]]
set -eu
fw=$1
soak=$2
seconds=$3
window=$4
speedup=${5:-5}
[ "$#" -ge 5 ] && shift 5 || shift "$#"
out=$(mktemp -d)
"$fw" --link tcp://127.0.0.1:0 --speedup "$speedup" >"$out/stdout" 2>"$out/stderr" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$out"' EXIT
i=0
until grep -qs "^link tcp" "$out/stdout"; do
  i=$((i + 1))
  if [ "$i" -gt 300 ]; then echo "apprentice-firmware did not start:"; cat "$out/stderr"; exit 1; fi
  sleep 0.1
done
url=$(sed -n 's/^link //p' "$out/stdout")
"$soak" --link "$url" --pid "$pid" --seconds "$seconds" --window-s "$window" "$@"
