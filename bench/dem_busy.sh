#!/bin/bash
# DEM under a busy machine (issue 20 defect 7): a 2-thread run of one specimen, idle and
# beside one CPU-bound process, and the ratio of the wall times (target <= 2.5 on a
# 2-core machine). Run it on an otherwise quiet machine:
#   bench/dem_busy.sh [MIXTOOL] [PARTICLES] [GYRATIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
M=${1:-build/release/tools/mixtool}
P=${2:-300}
G=${3:-10}
run() {
  local t0 t1
  t0=$(date +%s.%N)
  "$M" dem predict --gradation datasets/sp5_gradations.csv --blend rep_sp5 --pb 5.7 --gsb 2.72 --gb 1.03 \
    --gmm 2.504 --particles "$P" --gyrations "$G" --replicates 1 --threads 2 --format json > /dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }' 
}
idle=$(run)
# one competing CPU-bound process
sha256sum /dev/zero > /dev/null &
hog=$!
trap 'kill $hog 2>/dev/null || true' EXIT
busy=$(run)
kill $hog 2>/dev/null || true
wait $hog 2>/dev/null || true
ratio=$(awk -v a="$idle" -v b="$busy" 'BEGIN { printf "%.2f", b / a }')
echo "dem_busy: $P particles, $G gyrations, 2 threads: idle ${idle} s, beside one CPU-bound process ${busy} s, ratio ${ratio} (target <= 2.5)"
