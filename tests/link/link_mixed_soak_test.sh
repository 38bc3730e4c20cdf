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
. "$(dirname "$0")/start_firmware.sh"
start_firmware "$fw" --speedup "$speedup"
"$soak" --link "$url" --pid "$pid" --seconds "$seconds" --window-s "$window" "$@"
