#!/bin/sh
# The authenticated link end to end, over real TCP: apprentice-firmware refuses to serve a
# non-loopback address without a key and a key file others may read; with --key it serves
# 0.0.0.0, `apprentice status` with the key is served, with another key or none it gets a clear
# refusal, a keyed host gets one from a plain firmware, and the Python peer written from
# docs/link.md is served and sees its replayed and reordered envelopes refused and counted.
#   link_auth_test.sh FIRMWARE APPRENTICE PEER
set -eu
fw=$1
cli=$2
peer=$3
out=$(mktemp -d)
pids=""
trap 'for p in $pids; do kill "$p" 2>/dev/null || true; done; rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Starts a firmware with the given arguments; sets $url to its link URL.
start() {
  name=$1
  shift
  "$fw" --speedup 0 "$@" >"$out/$name.out" 2>"$out/$name.err" &
  pids="$pids $!"
  i=0
  until grep -q "^link " "$out/$name.out"; do
    i=$((i + 1))
    if [ "$i" -gt 300 ]; then cat "$out/$name.err"; fail "$name did not start"; fi
    sleep 0.1
  done
  url=$(sed -n 's/^link //p' "$out/$name.out")
}

# A non-loopback address without a key is refused, naming --key.
if "$fw" --link tcp://0.0.0.0:0 --duration-s 1 >/dev/null 2>"$out/open.err"; then fail "served 0.0.0.0 without a key"; fi
grep -q "needs --key FILE" "$out/open.err" || { cat "$out/open.err"; fail "no clear refusal for 0.0.0.0"; }

# Key files: one from `apprentice keygen`, one by hand as the docs say (mode 0600); one others
# may read is refused, and keygen does not overwrite.
"$cli" keygen --out "$out/a.key" >/dev/null
[ "$(stat -c %a "$out/a.key")" = 600 ] || fail "keygen's key is not mode 600"
if "$cli" keygen --out "$out/a.key" 2>/dev/null; then fail "keygen overwrote a key"; fi
head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \n' >"$out/b.key"
chmod 600 "$out/b.key"
cp "$out/a.key" "$out/open.key"
chmod 644 "$out/open.key"
if "$fw" --key "$out/open.key" --duration-s 1 >/dev/null 2>"$out/mode.err"; then fail "took a key others may read"; fi
grep -q "chmod 600" "$out/mode.err" || { cat "$out/mode.err"; fail "no clear refusal for the key's mode"; }

start keyed --link tcp://0.0.0.0:0 --key "$out/a.key"
keyed=$(echo "$url" | sed 's/0\.0\.0\.0/127.0.0.1/')
"$cli" status --link "$keyed" --key "$out/a.key" --json >"$out/ok.json" 2>"$out/ok.err" || { cat "$out/ok.err"; fail "status with the key"; }
grep -q '"handshaken": true' "$out/ok.json" || { cat "$out/ok.json"; fail "not handshaken"; }
if "$cli" status --link "$keyed" --key "$out/b.key" >/dev/null 2>"$out/wrong.err"; then fail "served another key"; fi
grep -q "key is not this firmware's" "$out/wrong.err" || { cat "$out/wrong.err"; fail "no clear refusal of a wrong key"; }
if "$cli" status --link "$keyed" >/dev/null 2>"$out/none.err"; then fail "served a host without a key"; fi
grep -q "requires an authenticated link" "$out/none.err" || { cat "$out/none.err"; fail "no clear refusal without a key"; }

/usr/bin/python3 "$peer" --link "$keyed" --key "$out/a.key" --meddle >"$out/peer.json" || { cat "$out/peer.json"; fail "python peer"; }
cat "$out/peer.json"
/usr/bin/python3 - "$out/peer.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["accepted"] and s["handshaken"], s
link = s["link"]
assert link["replayed"] == 1 and link["reordered"] == 1, link
# The two refused hosts before: a wrong key and a plain Hello, counted.
assert link["auth_failed"] >= 1 and link["auth_missing"] >= 1, link
PY

start plain
if "$cli" status --link "$url" --key "$out/a.key" >/dev/null 2>"$out/plain.err"; then fail "a plain firmware served a keyed host"; fi
grep -q "has no link key" "$out/plain.err" || { cat "$out/plain.err"; fail "no clear refusal from a plain firmware"; }
echo "authenticated link: all refusals clear, peer served"
