# Sourced by the link's test scripts: start_firmware FIRMWARE ARGS... starts apprentice-firmware
# with ARGS on the link $LINK_SPEC (default a free loopback port; "serial:pty" for a new
# pseudo-terminal), its stdout and stderr in $out (which the caller made), kills it when the
# script exits, and waits for its link line: then $pid and $url are set.
start_firmware() {
  fw=$1
  shift
  "$fw" --link "${LINK_SPEC:-tcp://127.0.0.1:0}" "$@" >"$out/stdout" 2>"$out/stderr" &
  pid=$!
  trap 'kill "$pid" 2>/dev/null || true; rm -rf "$out"' EXIT
  i=0
  until grep -qs "^link " "$out/stdout"; do
    i=$((i + 1))
    if [ "$i" -gt 300 ]; then echo "apprentice-firmware did not start:"; cat "$out/stderr"; exit 1; fi
    sleep 0.1
  done
  url=$(sed -n 's/^link //p' "$out/stdout")
}
