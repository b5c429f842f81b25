#!/usr/bin/env bash
# mixtool's ANOVA and Tukey against its peers, side by side in one run (issue 21):
#  (a) 2,000,000 rows x 40 groups (about 27 MB): `mixtool tukey --anova` (ANOVA, Brown-Forsythe,
#      Tukey and letters from one read of the file; also `mixtool anova` + `mixtool tukey` as two
#      runs) against pandas + scipy (read_csv, scipy.stats.f_oneway, scipy.stats.tukey_hsd);
#  (b) 150 groups x 6: `mixtool tukey` against R (TukeyHSD + multcompView::multcompLetters);
#  and the floor, a plain read of each file (cat > /dev/null; wc -l).
# Each command runs REPS times (default 5), interleaved; the median wall time is reported.
# Needs python3-pandas and python3-scipy (Debian packages) and R with multcompView.
# Usage: bench/stats_peers.sh [path/to/mixtool] [workdir] [reps]
# PARTS=a (or b) runs one part only (R's multcompLetters in (b) takes about 30 s of CPU a run).
set -euo pipefail
mixtool=${1:-build/release/tools/mixtool}
work=${2:-/tmp/mixtool-bench}
reps=${3:-5}
parts=${PARTS:-ab}
python=${PYTHON:-/usr/bin/python3}  # Debian's, where python3-pandas and python3-scipy install
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"
# The same files as bench/stats_bench.sh.
if [ ! -s "$work/a.csv" ]; then
  awk 'BEGIN{srand(42); print "mix,stiffness_GPa";
       for(i=0;i<2000000;i++){g=i%40; printf "M%02d,%.6f\n", g, 5+0.01*g+(rand()+rand()+rand()-1.5)}}' > "$work/a.csv"
fi
if [ ! -s "$work/b.csv" ]; then
  awk 'BEGIN{srand(7); print "mix,replicate,stiffness_GPa";
       for(g=0;g<150;g++) for(r=1;r<=6;r++) printf "G%03d,%d,%.5f\n", g, r, 5+0.02*g+0.3*(rand()+rand()+rand()-1.5)}' > "$work/b.csv"
fi
cat > "$work/peer_a.py" <<'EOF'
import sys
import pandas as pd
from scipy import stats
d = pd.read_csv(sys.argv[1])
groups = [g.to_numpy() for _, g in d.groupby("mix", sort=False)["stiffness_GPa"]]
print(stats.f_oneway(*groups))
r = stats.tukey_hsd(*groups)
print(r.pvalue.shape)
EOF
cat > "$work/peer_b.R" <<'EOF'
suppressMessages(library(multcompView))
a <- commandArgs(trailingOnly = TRUE)
d <- read.csv(a[1]); d$mix <- factor(d$mix, levels = unique(d$mix))
t <- TukeyHSD(aov(stiffness_GPa ~ mix, d))$mix
p <- t[, "p adj"]; names(p) <- rownames(t)
l <- multcompLetters(p)
cat(length(l$Letters), "\n")
EOF
"$python" -c 'import scipy, pandas' || { echo "needs python3-scipy and python3-pandas" >&2; exit 1; }

# One run: "wall cpu" (cpu = user + sys, which a loaded machine distorts less than wall).
wall() { /usr/bin/time -f "%e %U %S" "$@" > /dev/null 2> "$work/time.txt" || { cat "$work/time.txt" >&2; exit 1; }
         tail -1 "$work/time.txt" | awk '{printf "%s:%.2f", $1, $2 + $3}'; }
declare -A t
names=()
[[ $parts == *a* ]] && names+=(read_a wc_a one_a mixtool_a peer_a)
[[ $parts == *b* ]] && names+=(read_b mixtool_b peer_b)
for _ in $(seq "$reps"); do
  if [[ $parts == *a* ]]; then
    t[read_a]+="$(wall sh -c "cat '$work/a.csv' > /dev/null; wc -l < '$work/a.csv'") "
    t[wc_a]+="$(wall wc -l "$work/a.csv") "
    t[one_a]+="$(wall "$mixtool" tukey "$work/a.csv" --anova) "
    t[mixtool_a]+="$(wall sh -c "'$mixtool' anova '$work/a.csv' && '$mixtool' tukey '$work/a.csv'") "
    t[peer_a]+="$(wall "$python" "$work/peer_a.py" "$work/a.csv") "
  fi
  if [[ $parts == *b* ]]; then
    t[read_b]+="$(wall sh -c "cat '$work/b.csv' > /dev/null; wc -l < '$work/b.csv'") "
    t[mixtool_b]+="$(wall "$mixtool" tukey "$work/b.csv") "
    t[peer_b]+="$(wall Rscript "$work/peer_b.R" "$work/b.csv") "
  fi
done
# median of field f (1 wall, 2 cpu)
median() { tr ' ' '\n' <<< "$1" | grep . | cut -d: -f"$2" | sort -n | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
declare -A w c
for n in "${names[@]}"; do w[$n]=$(median "${t[$n]}" 1); c[$n]=$(median "${t[$n]}" 2); done
ratio() { echo "$1 / ($2 + 0.005)" | bc -l; }  # +5 ms: /usr/bin/time's resolution is 10 ms
echo "median of $reps runs, $(nproc) cores, load average $(cut -d' ' -f1 /proc/loadavg), $(date -u +%Y-%m-%d)"
echo "                                             wall     cpu"
if [[ $parts == *a* ]]; then
printf '(a) 2,000,000 rows x 40 groups (%s MB)\n' "$(( $(stat -c %s "$work/a.csv") / 1000000 ))"
printf '  plain read (cat + wc -l)                  %6.2f s %6.2f s\n' "${w[read_a]}" "${c[read_a]}"
printf '  wc -l alone                               %6.2f s %6.2f s\n' "${w[wc_a]}" "${c[wc_a]}"
printf '  mixtool tukey --anova (one run)           %6.2f s %6.2f s  (%.1fx the plain read, wall)\n' \
  "${w[one_a]}" "${c[one_a]}" "$(ratio "${w[one_a]}" "${w[read_a]}")"
printf '  mixtool anova + mixtool tukey (two runs)  %6.2f s %6.2f s  (%.1fx the plain read, wall)\n' \
  "${w[mixtool_a]}" "${c[mixtool_a]}" "$(ratio "${w[mixtool_a]}" "${w[read_a]}")"
printf '  pandas read_csv + f_oneway + tukey_hsd    %6.2f s %6.2f s\n' "${w[peer_a]}" "${c[peer_a]}"
printf '  -> mixtool tukey --anova %.1fx faster (wall), %.1fx (cpu); two runs %.1fx (wall), %.1fx (cpu)\n' \
  "$(ratio "${w[peer_a]}" "${w[one_a]}")" "$(ratio "${c[peer_a]}" "${c[one_a]}")" \
  "$(ratio "${w[peer_a]}" "${w[mixtool_a]}")" "$(ratio "${c[peer_a]}" "${c[mixtool_a]}")"
fi
[[ $parts == *b* ]] || exit 0
echo "(b) 150 groups x 6 (11,175 pairs)"
printf '  plain read (cat + wc -l)                  %6.2f s %6.2f s\n' "${w[read_b]}" "${c[read_b]}"
printf '  mixtool tukey (letters)                   %6.2f s %6.2f s  (%.1fx the plain read, wall)\n' \
  "${w[mixtool_b]}" "${c[mixtool_b]}" "$(ratio "${w[mixtool_b]}" "${w[read_b]}")"
printf '  R TukeyHSD + multcompLetters              %6.2f s %6.2f s  -> mixtool %.1fx faster (wall), %.1fx (cpu)\n' \
  "${w[peer_b]}" "${c[peer_b]}" "$(ratio "${w[peer_b]}" "${w[mixtool_b]}")" "$(ratio "${c[peer_b]}" "${c[mixtool_b]}")"
