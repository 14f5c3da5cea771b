#!/usr/bin/env bash
# The file dialogs at the three review sizes: the File menu, Open (Ctrl+O), the table's
# Save (Ctrl+E) and the Replace question. Needs xvfb, xdotool, imagemagick. Usage:
# scripts/dialogs.sh OUT_DIR UNIT
set -uo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
out=$(realpath -m "$1") unit=$(realpath "$2")
mkdir -p "$out"
bin=target/release/allan-studio
Xvfb :77 -screen 0 1920x1080x24 > /dev/null 2>&1 &
xvfb=$!
export DISPLAY=:77
sleep 1
for size in 1000x700 1400x900 1920x1080; do
  w=${size%x*} h=${size#*x}
  home=$(mktemp -d)
  mkdir -p $home/work/sub; echo x > $home/work/report.csv; cp "$unit" $home/work/ 2>/dev/null
  (cd $home/work && HOME=$home XDG_DATA_HOME=$home/data XDG_CONFIG_HOME=$home/config XDG_RUNTIME_DIR=$home \
    $root/$bin "$unit" > $home/log 2>&1) &
  app=$!
  win=""
  for _ in $(seq 300); do
    win=$(xdotool search --name "Allan Studio" 2> /dev/null | head -1 || true)
    [ -n "$win" ] && break
    sleep 0.2
  done
  xdotool windowmove "$win" 0 0 windowsize "$win" "$w" "$h"
  sleep 8
  shot() { sleep 1.2; import -window root -crop "${w}x${h}+0+0" "$out/$1-$size.png"; }
  xdotool mousemove $((w / 2)) $((h - 8)) click 1
  xdotool mousemove 20 12 click 1   # File menu
  shot menu
  xdotool key Escape; sleep 0.3
  xdotool key ctrl+o
  shot open
  xdotool key Escape; sleep 0.5
  xdotool key ctrl+e
  shot save
  xdotool key Return   # report.csv exists: the question
  shot replace
  kill $app 2> /dev/null; wait $app 2> /dev/null
  cp $home/log "$out/log-$size.txt"
  rm -rf "$home"
done
kill $xvfb
