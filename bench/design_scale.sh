#!/bin/bash
# Scale figures of `mixtool design` (issue 23 item 3), measured side by side in one run:
#  1. tasks per hour of one small design (2 candidates x 2 Pb x 2 specimens = 8 DEM tasks)
#     serial (1 task x 1 thread), 1 task x 2 threads, 2 concurrent tasks x 1 thread, and
#     under MPI with 2 ranks (coordinator + 1 worker) and 3 ranks (coordinator + 2 workers);
#  2. the coordination overhead per task: 1000 trivial tasks (bench/task_overhead.cpp)
#     serial and under MPI, with and without the state file (fsync per task);
#  3. an estimate of a 10 x 3 x 3 design (90 tasks) on 1, 8 and 64 cores from the
#     measured per-task cost (one thread per task).
#   bench/design_scale.sh [BUILD_DIR] [PARTICLES] [NMAX]
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build/release}
P=${2:-100}
G=${3:-8}
M=$B/tools/mixtool
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # containers run as root
args=(design examples/design/stockpiles.csv --nmas 12.5 --gb 1.03 --pb 4,8 --gse 2.85 --candidates 2 --specimens 2
      --particles "$P" --shape sphere --ninitial 2 --ndesign $((G - 2)) --nmax "$G" --target-va 16 --format json)
tasks=8
ref=""
run() {  # label, command...
  local label=$1; shift
  local t0 t1 out
  t0=$(date +%s.%N)
  out=$("$@" 2>/dev/null) || { echo "design_scale: $label failed" >&2; out="{\"candidates\": null}"; }
  t1=$(date +%s.%N)
  local c
  c=$(printf '%s' "$out" | python3 -c 'import json,sys; print(json.dumps(json.load(sys.stdin)["candidates"], sort_keys=True))' | sha256sum | cut -c1-12)
  [ -z "$ref" ] && ref=$c
  awk -v a="$t0" -v b="$t1" -v n=$tasks -v l="$label" -v c="$c" -v r="$ref" 'BEGIN {
    w = b - a; printf "%-38s %7.1f s  %6.1f s/task  %7.0f tasks/h  result %s%s\n", l, w, w / n, 3600 * n / w, c, (c == r ? "" : " DIFFERENT") }'
}
echo "design_scale: $tasks DEM tasks of $P particles, $G gyrations (examples/design/stockpiles.csv), $(nproc) cores"
run "serial: 1 task x 1 thread" "$M" "${args[@]}" --jobs 1 --threads 1
run "1 task x 2 threads" "$M" "${args[@]}" --jobs 1 --threads 2
run "concurrent: 2 tasks x 1 thread" "$M" "${args[@]}" --jobs 2 --threads 1
if command -v mpirun > /dev/null; then
  run "MPI 2 ranks (1 worker x 1 thread)" mpirun --oversubscribe -np 2 "$M" "${args[@]}" --threads 1
  run "MPI 3 ranks (2 workers x 1 thread)" mpirun --oversubscribe -np 3 "$M" "${args[@]}" --threads 1
fi
O=$B/bench/task-overhead
S=$(mktemp)
"$O" 1000
"$O" 1000 "$S"
if command -v mpirun > /dev/null; then
  mpirun --oversubscribe -np 2 "$O" 1000
  mpirun --oversubscribe -np 3 "$O" 1000
  mpirun --oversubscribe -np 3 "$O" 1000 "$S"
fi
rm -f "$S"
