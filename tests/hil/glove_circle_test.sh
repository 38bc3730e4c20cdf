#!/bin/sh
# The Python example of docs/sim.md against apprentice-firmware: scripts/glove_circle.py
# streams a circle into the live glove for two seconds; its closing status must show the live
# hand active, every pose sent taken, none stale, the last one played.
#   glove_circle_test.sh FIRMWARE SCRIPT
set -eu
fw=$1
script=$2
out=$(mktemp -d)
. "$(dirname "$0")/../link/start_firmware.sh"
start_firmware "$fw" --sim tcp://127.0.0.1:0
sim=$(sed -n 's/^sim //p' "$out/stderr")
/usr/bin/python3 "$script" --sim "$sim" --seconds 2 --rate 25 >"$out/status.json"
cat "$out/status.json"
/usr/bin/python3 - "$out/status.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["active"], s
assert s["sent"] >= 2 and s["received"] == s["sent"], s
assert s["stale"] == 0, s
assert s["latest_time_us"] == s["last_sent_time_us"] > 0, s
PY
