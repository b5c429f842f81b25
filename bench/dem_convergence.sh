#!/usr/bin/env bash
# Convergence of the DEM's time compression, stiffness reduction and time step (issue 6):
# the same specimens (seeds; the loose specimen is prepared with fixed numerics) are
# compacted with the default numerics and with each of k, the stiffness reduction and
# dt/t_R halved in turn; the script prints the largest and the RMS change of the mean
# predicted %Gmm over N = 1..GYRATIONS. Target: < 0.3 %Gmm.
# Usage: bench/dem_convergence.sh [mixtool] [particles=300] [gyrations=50] [replicates=2] [threads=2]
# Base numerics from the environment (defaults = mixtool's): K=400 SR=5 DTF=0.6
set -euo pipefail
mixtool=${1:-build/release/tools/mixtool}
particles=${2:-300}
gyrations=${3:-50}
replicates=${4:-2}
threads=${5:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(dem predict --gradation datasets/sp5_gradations.csv --blend rep_sp5 --pb 5.7 --gsb 2.72 --gb 1.03
        --gmm 2.504 --gyrations "$gyrations" --particles "$particles" --replicates "$replicates"
        --threads "$threads" --format csv)
run() {  # name, extra options...
  local name=$1
  shift
  local t0 t1
  t0=$(date +%s.%N)
  "$mixtool" "${common[@]}" "$@" -o "$work/$name.csv" 2>/dev/null
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" -v n="$name $*" 'BEGIN { printf "%-44s %7.1f s\n", n, b - a }'
}
K=${K:-400}
SR=${SR:-5}
DTF=${DTF:-0.6}
half() { awk -v x="$1" 'BEGIN { print x / 2 }'; }
run base --time-compression "$K" --stiffness-reduction "$SR" --dt-fraction "$DTF"
run half_k --time-compression "$(half "$K")" --stiffness-reduction "$SR" --dt-fraction "$DTF"
run half_stiffness_reduction --time-compression "$K" --stiffness-reduction "$(half "$SR")" --dt-fraction "$DTF"
run half_dt --time-compression "$K" --stiffness-reduction "$SR" --dt-fraction "$(half "$DTF")"
for v in half_k half_stiffness_reduction half_dt; do
  # column 2 is the mean %Gmm over the replicates
  paste -d, "$work/base.csv" "$work/$v.csv" | awk -F, -v name="$v" '
    NR > 1 { d = $2 - $(NF/2 + 2); if (d < 0) d = -d; if (d > m) m = d; s += d * d; n++ }
    END { printf "%-26s max |change| %.3f %%Gmm, RMS %.3f %%Gmm over N = 1..%d\n", name, m, sqrt(s / n), n }'
done
