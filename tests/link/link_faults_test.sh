#!/bin/sh
# A scripted session over a link that loses 1 % of its bytes both ways: apprentice-firmware
# --link-faults loss=0.01 and link_faults_session, whose every command must complete through
# retries and every move end, with no watchdog fault (the heartbeats get through).
#   link_faults_test.sh FIRMWARE SESSION [SPEC] [ROUNDS]
set -eu
fw=$1
session=$2
spec=${3:-loss=0.01,seed=1}
rounds=${4:-4}
out=$(mktemp -d)
. "$(dirname "$0")/start_firmware.sh"
start_firmware "$fw" --speedup 1 --link-faults "$spec"
"$session" --link "$url" --rounds "$rounds" --json >"$out/session.json" || { cat "$out/session.json"; exit 1; }
cat "$out/session.json"
/usr/bin/python3 - "$out/session.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["failed"] == 0 and s["ok"] == s["commands"], s
assert s["motions_done"] == s["motions"], s
assert s["watchdog_faults"] == 0, s
assert s["retries"] > 0, s  # 1 % of the bytes lost: some commands needed a second try
PY
kill "$pid"
wait "$pid" 2>/dev/null || true
grep "link faults:" "$out/stderr"
