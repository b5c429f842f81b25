#!/usr/bin/env bash
# Benchmarks for `mixtool anova` and `mixtool tukey` (issue 2 targets on a 2-core machine):
#  (a) 2,000,000 rows in 40 groups (about 26 MB): anova and tukey each < 0.25 s, < 100 MB
#  (b) 150 groups x 6 replicates: tukey with letters (11,175 pairs) < 0.2 s
# Usage: bench/stats_bench.sh [path/to/mixtool] [workdir]
set -euo pipefail
mixtool=${1:-build/release/tools/mixtool}
work=${2:-/tmp/mixtool-bench}
mkdir -p "$work"
if [ ! -s "$work/a.csv" ]; then
  awk 'BEGIN{srand(42); print "mix,stiffness_GPa";
       for(i=0;i<2000000;i++){g=i%40; printf "M%02d,%.6f\n", g, 5+0.01*g+(rand()+rand()+rand()-1.5)}}' > "$work/a.csv"
fi
if [ ! -s "$work/b.csv" ]; then
  awk 'BEGIN{srand(7); print "mix,replicate,stiffness_GPa";
       for(g=0;g<150;g++) for(r=1;r<=6;r++) printf "G%03d,%d,%.5f\n", g, r, 5+0.02*g+0.3*(rand()+rand()+rand()-1.5)}' > "$work/b.csv"
fi
run() {  # best of 5 wall times, and peak memory
  local best=999 mem=0
  for _ in 1 2 3 4 5; do
    local out
    out=$( { /usr/bin/time -f "%e %M" "$@" > /dev/null; } 2>&1 | tail -1)
    local t=${out% *} m=${out#* }
    best=$(awk -v a="$t" -v b="$best" 'BEGIN{print (a<b)?a:b}')
    mem=$m
  done
  printf '%-60s best wall %6.3f s   peak RSS %6d KB\n' "$*" "$best" "$mem"
}
run "$mixtool" anova "$work/a.csv"
run "$mixtool" tukey "$work/a.csv"
run "$mixtool" tukey "$work/b.csv"
