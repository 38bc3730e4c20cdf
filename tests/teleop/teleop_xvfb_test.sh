#!/bin/sh
# apprentice teleop under Xvfb, driven by scripted input: without a display it refuses with the
# reason; on one, its window shows the scene camera's view of the table with the tool marker
# and the scenario's path; the pointer moved right, ten presses of w and the pointer back move
# the tool right (+x of the base for the camera over the path), up and back, as the
# screenshots and the recorded FixtureRun show; space closes the hand, q ends the run; `fixture train` learns from the
# recording. Every wait is for a condition, with a generous timeout, never a fixed speed.
#   teleop_xvfb_test.sh APPRENTICE RUN_SUMMARY WORKDIR
set -eu
app=$1
summary=$2
dir=$3
if [ "${TELEOP_TEST_INSIDE:-}" != 1 ]; then
  mkdir -p "$dir"
  if env -u DISPLAY "$app" teleop >/dev/null 2>"$dir/headless.err"; then echo "teleop without a display did not fail"; exit 1; fi
  grep -q "needs a display" "$dir/headless.err" || { cat "$dir/headless.err"; exit 1; }
  TELEOP_TEST_INSIDE=1 exec xvfb-run -a -s "-screen 0 1024x768x24" "$0" "$@"
fi

refused() {  # refused "what the message names" args...
  want=$1
  shift
  if "$app" teleop "$@" >/dev/null 2>"$dir/refused.err"; then echo "teleop $* did not fail"; exit 1; fi
  grep -q "$want" "$dir/refused.err" || { echo "teleop $*:"; cat "$dir/refused.err"; exit 1; }
}
refused "give a .pb file" --out "$dir/run.json"
refused "paced simulator" --speedup 0
refused "neither a built-in scenario" --scenario nowhere
refused "needs --sim" --link tcp://127.0.0.1:1
refused "frame-rate" --frame-rate 0
refused "nowhere.pb" --fixture "$dir/nowhere.pb"
refused "give --calibration" --link tcp://127.0.0.1:1 --sim tcp://127.0.0.1:2
refused "hand-speed" --hand-speed 0.5

rm -rf "$dir/demos" "$dir/model.pb"
mkdir -p "$dir/demos"
run="$dir/demos/person.pb"
"$app" teleop --scenario following --out "$run" --json >"$dir/report.json" 2>"$dir/teleop.log" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' EXIT
i=0
until grep -q "^teleoperating" "$dir/teleop.log"; do
  i=$((i + 1))
  if [ "$i" -gt 3000 ] || ! kill -0 "$pid" 2>/dev/null; then echo "teleop never started"; cat "$dir/teleop.log"; exit 1; fi
  sleep 0.1
done
i=0
until xdotool search --onlyvisible --name "apprentice teleop" >/dev/null 2>&1; do
  i=$((i + 1))
  if [ "$i" -gt 600 ]; then echo "no teleop window"; exit 1; fi
  sleep 0.1
done

# The screenshot's camera image (the window at the screen's corner, as Xvfb without a window
# manager puts it): the tool marker (the one magenta disc) as pixel count and centre, the
# table, the background beyond it and the intended path (green) as pixel counts.
count() {  # count COLOUR: pixels of that colour (6 % fuzz) in the camera image
  convert "$dir/shot.png" -crop 640x480+0+0 +repage -fuzz 6% -fill black +opaque "$1" -fill white -opaque "$1" \
    -format "%[fx:round(mean*w*h)]" info:
}
look() {
  import -window root "$dir/shot.png"
  tool=$(count "#ff00ff")
  set -- $(convert "$dir/shot.png" -crop 640x480+0+0 +repage -fuzz 12% -fill black +opaque "#ff00ff" -fill white \
    -opaque "#ff00ff" -trim -format "%w %h %X %Y" info:)
  tool_x=$(($3 + $1 / 2))
  tool_y=$(($4 + $2 / 2))
}
i=0
while :; do
  look
  table=$(count "srgb(150,153,159)")   # the renderer's grey table cloth, lit
  wall=$(count "srgb(62,57,52)")        # the dark background beyond the table's edge
  path=$(count "#00c800")
  echo "tool marker pixels: $tool at ($tool_x, $tool_y), table pixels: $table, background pixels: $wall, path pixels: $path"
  if [ "$tool" -gt 80 ] && [ "$tool" -lt 400 ] && [ "$table" -gt 60000 ] && [ "$wall" -gt 5000 ] && [ "$path" -gt 300 ]
  then break; fi
  i=$((i + 1))
  if [ "$i" -gt 120 ]; then echo "the screenshot does not show the tool on the table with the path"; exit 1; fi
  sleep 1
done
cp "$dir/shot.png" "$dir/start.png"
x0=$tool_x
y0=$tool_y

# The pointer from the tool 100 px to the right (about 15 cm at the tool, within the arm's
# reach with the tool down), in 10 px steps; the tool's marker follows it right by more than
# 60 px. Only then the hand 10 cm up: two separate lines, along x and along z, for the fixture
# training to tell apart (up while still moving right gives a fan of directions it may take
# for one line).
xdotool mousemove "$x0" "$y0"
sleep 0.2
k=1
while [ "$k" -le 10 ]; do
  xdotool mousemove "$((x0 + 10 * k))" "$y0"
  sleep 0.05
  k=$((k + 1))
done
wait_for() {  # wait_for WHAT CONDITION: screenshots until the shell condition holds (300 tries)
  i=0
  while :; do
    look
    echo "tool marker at ($tool_x, $tool_y)"
    if [ "$tool" -gt 80 ] && eval "$2"; then break; fi
    i=$((i + 1))
    if [ "$i" -gt 300 ]; then echo "the tool did not follow $1"; cat "$dir/teleop.log"; exit 1; fi
    sleep 1
  done
}
wait_for "the pointer" '[ "$((tool_x - x0))" -gt 60 ]'
x1=$tool_x
sleep 2  # let the hand settle (a still marker is not checked: the tool shakes a little)
xdotool key --delay 150 w w w w w w w w w w
wait_for "the keys" '[ "$((y0 - tool_y))" -gt 20 ] && [ "$((tool_x - x1))" -gt -15 ]'
# And the pointer back left: a third line (-x), so that one short demonstration holds lines
# enough for the training's choice of their number.
sleep 2
k=9
while [ "$k" -ge 0 ]; do
  xdotool mousemove "$((x0 + 10 * k))" "$y0"
  sleep 0.05
  k=$((k - 1))
done
wait_for "the pointer back" '[ "$((tool_x - x0))" -lt 30 ] && [ "$((y0 - tool_y))" -gt 20 ]'
cp "$dir/shot.png" "$dir/moved.png"
xdotool key space
sleep 1
xdotool key q
i=0
while kill -0 "$pid" 2>/dev/null; do
  i=$((i + 1))
  if [ "$i" -gt 600 ]; then echo "q did not end teleop"; exit 1; fi
  sleep 0.1
done
trap - EXIT
wait "$pid" || { echo "teleop failed"; cat "$dir/teleop.log"; exit 1; }
cat "$dir/report.json"
grep -q '"hand_closures": 1' "$dir/report.json" || { echo "the hand was not closed once"; exit 1; }

# The recording: the tool went more than 8 cm along +x, rose by more than 7 cm and came back
# along -x to within 5 cm of its start's x, staying within 3 cm of it in y.
line=$("$summary" "$run")
echo "$line"
set -- $line
[ "$1" = samples ] && [ "$2" -gt 100 ] || { echo "too few samples"; exit 1; }
ok=$(echo "(${12} - $4) > 0.08 && (${14} - $6) > 0.07 && ($8 - $4) < 0.05 && ($4 - $8) < 0.05 && (${13} - $5) < 0.03" \
  | bc -l)
[ "$ok" = 1 ] || { echo "the recorded tool did not move right, up and back"; exit 1; }

# fixture train takes the person's demonstration.
"$app" fixture train "$dir/demos" --out "$dir/model.pb" --json >"$dir/train.json"
grep -q '"demonstrations": 1' "$dir/train.json" || { cat "$dir/train.json"; exit 1; }
[ "$(grep -c '"direction"' "$dir/train.json")" -ge 2 ] || { echo "fewer than two line states"; cat "$dir/train.json"; exit 1; }
[ -s "$dir/model.pb" ] || { echo "no model written"; exit 1; }
echo "teleop under Xvfb: ok"
