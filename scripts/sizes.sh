#!/usr/bin/env bash
# The window at the three sizes it is reviewed at (1000x700, 1400x900, 1920x1080) on one
# unit: Curves (with the results table under it), Compare, Raw, Stationarity and Spectrum,
# each size from a fresh settings folder. Needs xvfb, xdotool and imagemagick.
# Usage: scripts/sizes.sh OUT_DIR UNIT LABEL [LOAD_SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
out=$1 unit=$2 label=$3 wait=${4:-10}
mkdir -p "$out"
bin=target/release/allan-studio
[ -x "$bin" ] || cargo build --release
Xvfb :78 -screen 0 1920x1080x24 > /dev/null 2>&1 &
xvfb=$!
app=""
home=""
trap 'kill $app $xvfb 2> /dev/null || true; rm -rf "$home"' EXIT
export DISPLAY=:78
sleep 1
for size in 1000x700 1400x900 1920x1080; do
  w=${size%x*} h=${size#*x}
  home=$(mktemp -d)
  HOME=$home XDG_DATA_HOME=$home/data XDG_CONFIG_HOME=$home/config XDG_RUNTIME_DIR=$home \
    "$bin" "$unit" &
  app=$!
  win=""
  for _ in $(seq 300); do
    win=$(xdotool search --name "Allan Studio" 2> /dev/null | head -1 || true)
    [ -n "$win" ] && break
    sleep 0.2
  done
  xdotool windowmove "$win" 0 0 windowsize "$win" "$w" "$h"
  sleep "$wait"
  shot() { xdotool mousemove $((w / 2)) $((h - 8)); sleep 1.5; import -window root -crop "${w}x${h}+0+0" "$out/$label-$1-$size.png"; }
  xdotool mousemove $((w / 2)) $((h - 8)) click 1 # focus (the status bar)
  # The tabs sit by the side panel (its default width at every size).
  xdotool mousemove 344 43 click 1 # Curves
  shot curves
  xdotool mousemove 414 43 click 1 # Compare
  shot compare
  xdotool mousemove 478 43 click 1 # Raw
  shot raw
  xdotool mousemove 548 43 click 1 # Stationarity (computed when first shown)
  sleep 4
  shot stationarity
  xdotool mousemove 633 43 click 1 # Spectrum
  shot spectrum
  kill $app 2> /dev/null || true
  wait $app 2> /dev/null || true
  rm -rf "$home"
done
