#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 600), two at a time (two cores), and
# prints libFuzzer's final line of each (executions, coverage). Needs cargo-fuzz
# (`cargo install cargo-fuzz`); the stable toolchain is told to accept its flags.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
secs=${1:-600}
shift || true
targets=${*:-text binary unit bag pipeline session growing steps settings}
export RUSTC_BOOTSTRAP=1
# The readers take a share of the available memory; libFuzzer stops a run above 2 GB RSS,
# so the readers are told of 1 GB (as a machine with that much free would be).
export ALLAN_STUDIO_MEMORY_LIMIT=${ALLAN_STUDIO_MEMORY_LIMIT:-1000000000}
cargo fuzz build --release
mkdir -p logs
run() {
  # A copy of the seed corpus, so that what the run finds stays out of the repository.
  work=$(mktemp -d)
  cp -r "corpus/$1/." "$work/"
  cargo fuzz run --release "$1" "$work" -- -max_total_time="$secs" -rss_limit_mb=2048 \
    > "logs/$1.log" 2>&1 || { echo "$1: FAILED (fuzz/logs/$1.log)"; return 1; }
  echo "$1: $(grep -E '^(#[0-9]+|Done)' "logs/$1.log" | tail -2 | tr '\n' ' ')"
  rm -rf "$work"
}
set -- $targets
while [ $# -gt 0 ]; do
  run "$1" &
  a=$!
  b=""
  if [ $# -gt 1 ]; then
    run "$2" &
    b=$!
  fi
  wait "$a" || true
  if [ -n "$b" ]; then wait "$b" || true; fi
  shift
  if [ $# -gt 0 ]; then shift; fi
done
