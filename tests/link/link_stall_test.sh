#!/bin/sh
# A link that stalls for a second while the arm moves: the watchdog fault comes within 250 ms
# (plus one heartbeat period) of the stall's start, and the arm comes to rest.
#   link_stall_test.sh FIRMWARE REPORT
set -eu
fw=$1
report=$2
out=$(mktemp -d)
. "$(dirname "$0")/start_firmware.sh"
start_firmware "$fw" --speedup 1 --link-faults stall_every_s=4,stall_s=1
"$report" --link "$url" --stall-every-s 4 --stall-s 1 --json >"$out/report.json" || { cat "$out/report.json"; exit 1; }
cat "$out/report.json"
/usr/bin/python3 - "$out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["speed_at_stall_rad_s"] > 0.2, r             # the arm was moving when the link stalled
assert 0.20 <= r["watchdog_after_s"] <= 0.28, r       # 250 ms after the last heartbeat
assert 0 < r["stopped_after_s"] < 2.0, r
PY
