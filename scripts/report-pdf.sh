#!/usr/bin/env bash
# The HTML report of the bundled sample unit, printed to PDF by headless Chromium, and its
# first page as PNG for README: assets/report-page1.png. Also the MA1 figure as PNG and
# SVG (assets/figure-ma1.png, .svg). Needs chromium and poppler-utils (pdftoppm).
# Usage: scripts/report-pdf.sh [OUT_DIR]   (default assets/)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-assets}
mkdir -p "$out"
bin=target/release/allan-studio
[ -x "$bin" ] || cargo build --release
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" report sample_data/bins/unit.toml --format html -o "$tmp/report.html"
chromium --headless --no-sandbox --disable-gpu --no-pdf-header-footer \
  --user-data-dir="$tmp/profile" --print-to-pdf="$tmp/report.pdf" "file://$tmp/report.html" 2> /dev/null
pdfinfo "$tmp/report.pdf" | grep -E "^Pages"
pdftoppm -png -r 90 -f 1 -l 1 -singlefile "$tmp/report.pdf" "$out/report-page1"
[ -z "${PAGES:-}" ] || pdftoppm -png -r 90 -f 2 -l 7 "$tmp/report.pdf" "$out/report-page"
"$bin" report sample_data/bins/unit.toml --format png --channel MA1 --dpi 150 -o "$out/figure-ma1.png"
"$bin" report sample_data/bins/unit.toml --format svg --channel MA1 -o "$out/figure-ma1.svg"
ls -l "$out"/report-page1.png "$out"/figure-ma1.png "$out"/figure-ma1.svg
