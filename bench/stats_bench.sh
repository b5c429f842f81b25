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
run() {  # median and best of 7 wall times, median CPU (user + sys), peak memory
  local times=()
  for _ in 1 2 3 4 5 6 7; do
    times+=("$( { /usr/bin/time -f "%e %U %S %M" "$@" > /dev/null; } 2>&1 | tail -1)")
  done
  printf '%s\n' "${times[@]}" | sort -n | awk -v cmd="$*" '{w[NR]=$1; u[NR]=$2; s[NR]=$3; m[NR]=$4}
    END {k = int((NR + 1) / 2);
         printf "%-56s median wall %5.3f s (best %5.3f)  user %4.2f + sys %4.2f s  peak RSS %6d KB\n",
                cmd, w[k], w[1], u[k], s[k], m[k]}'
}
run "$mixtool" anova "$work/a.csv"
run "$mixtool" tukey "$work/a.csv"
run "$mixtool" tukey "$work/b.csv"
