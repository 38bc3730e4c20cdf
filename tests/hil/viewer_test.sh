#!/bin/sh
# apprentice-firmware --viewer under Xvfb: Simbody's visualizer opens a window showing the live
# simulation, and a screenshot of it holds the orange arm (thousands of pixels of its hue) on
# the table; without a display the firmware refuses --viewer with the reason.
#   viewer_test.sh FIRMWARE SCENE SCREENSHOT
set -eu
fw=$1
scene=$2
shot=$3
if [ "${VIEWER_TEST_INSIDE:-}" != 1 ]; then
  if env -u DISPLAY "$fw" --link tcp://127.0.0.1:0 --viewer --duration-s 1 >/dev/null 2>"$shot.err"; then
    echo "--viewer without a display did not fail"; exit 1
  fi
  grep -q "needs a display" "$shot.err" || { cat "$shot.err"; exit 1; }
  VIEWER_TEST_INSIDE=1 exec xvfb-run -a -s "-screen 0 1024x768x24" "$0" "$@"
fi
"$fw" --link tcp://127.0.0.1:0 --scene "$scene" --viewer --duration-s 600 >/dev/null 2>"$shot.log" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' EXIT
# The visualizer's window, then frames with the arm in them.
i=0
until xdotool search --name "apprentice-firmware" >/dev/null 2>&1; do
  i=$((i + 1))
  if [ "$i" -gt 600 ]; then echo "no viewer window"; cat "$shot.log"; exit 1; fi
  sleep 0.1
done
i=0
while :; do
  import -window root "$shot"
  arm=$(convert "$shot" -fx "(hue>0.05 && hue<0.12 && saturation>0.6 && lightness>0.08) ? 1 : 0" \
    -format "%[fx:round(mean*w*h)]" info:)
  table=$(convert "$shot" -fx "(hue>0.05 && hue<0.15 && saturation>0.1 && saturation<0.45 && lightness>0.4) ? 1 : 0" \
    -format "%[fx:round(mean*w*h)]" info:)
  echo "arm pixels: $arm, table pixels: $table"
  if [ "$arm" -gt 5000 ] && [ "$table" -gt 20000 ]; then exit 0; fi
  i=$((i + 1))
  if [ "$i" -gt 30 ]; then echo "the screenshot $shot does not show the arm on the table"; exit 1; fi
  sleep 1
done
