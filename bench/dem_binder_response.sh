#!/usr/bin/env bash
# Binder response of the DEM prediction (issue 22, docs/dem/validation.md): %Gmm at
# N_design = 50 against Pb over the design Pb ± 0.75 % in steps of 0.25 %, for Indiana
# Cat 3 N50 (Table 5.3, Table 4.1; design Pb 6.0, Gse 2.798 held) and Rep. SP5 (Table 5.9,
# Table 5.11; design Pb 5.7, Gse 2.741 held), REPLICATES specimens per point in the default
# mould. Gmm at each Pb from the held Gse: Gmm = 100 / (Ps/Gse + Pb/Gb) (MS-2).
#
# Usage: bench/dem_binder_response.sh [mixtool] [replicates=6] [threads=2] [out=build/binder_response]
#                                     [law=default] [extra mixtool options...]
#   e.g. ... 6 2 OUT composition --fines-jamming 0.747314
#   replicates = plot: no runs, only the summary and the figure of the OUT/*.dat present.
#   MIXES="rep_sp5" (environment) sweeps only the mixes named (default: cat3 rep_sp5).
# Writes OUT/binder_response_LAW.dat (mix, Pb %, Gmm, %Gmm mean, SD, SE of the mean), then
# prints each step and the least-squares slope per 0.5 % Pb with its standard error for
# every law in OUT, and draws OUT/binder_response.svg (gnuplot script and data beside it).
set -euo pipefail
mixtool=${1:-build/release/tools/mixtool}
replicates=${2:-6}
threads=${3:-2}
out=${4:-build/binder_response}
law=${5:-default}
shift $(( $# < 5 ? $# : 5 ))
extra=("$@")
mkdir -p "$out"

gmm_at() {  # Gse Gb Pb -> Gmm
  awk -v gse="$1" -v gb="$2" -v pb="$3" 'BEGIN { printf "%.4f", 100 / ((100 - pb) / gse + pb / gb) }'
}

sweep() {  # dat label gradation-options design-Pb Gsb Gse
  local dat=$1 label=$2 grad=$3 design=$4 gsb=$5 gse=$6
  local step pb gmm json
  for step in -3 -2 -1 0 1 2 3; do
    pb=$(awk -v d="$design" -v s="$step" 'BEGIN { printf "%.2f", d + 0.25 * s }')
    gmm=$(gmm_at "$gse" 1.03 "$pb")
    # shellcheck disable=SC2086
    if ! json=$("$mixtool" dem predict $grad --pb "$pb" --gsb "$gsb" --gb 1.03 --gmm "$gmm" \
           --gyrations 50 --replicates "$replicates" --threads "$threads" --format json "${extra[@]}"); then
      echo "$label $pb $gmm NA NA NA" | tee -a "$dat"  # a run the DEM checks stopped (its message is above)
      continue
    fi
    echo "$json" | python3 -c '
import json, math, sys
d = json.load(sys.stdin)
row = [c for c in d["curve"] if c["gyration"] == 50][0]
n = d["diagnostics"]["replicates"]
print(sys.argv[1], sys.argv[2], sys.argv[3], "%.3f" % row["percent_gmm_mean"],
      "%.3f" % row["percent_gmm_sd"], "%.3f" % (row["percent_gmm_sd"] / math.sqrt(n)))
' "$label" "$pb" "$gmm" | tee -a "$dat"
  done
}

if [ "$replicates" != plot ]; then
  dat="$out/binder_response_$law.dat"
  echo "# mix pb_pct gmm percent_gmm_N50_mean sd se ($replicates specimens per point, law $law: ${extra[*]:-defaults}; bench/dem_binder_response.sh)" > "$dat.tmp"
  mixes=" ${MIXES:-cat3 rep_sp5} "
  [[ $mixes == *" cat3 "* ]] && sweep "$dat.tmp" cat3 "--gradation datasets/indiana_sp5_mix_design.csv" 6.0 2.692 2.798
  [[ $mixes == *" rep_sp5 "* ]] && sweep "$dat.tmp" rep_sp5 "--gradation datasets/sp5_gradations.csv --blend rep_sp5" 5.7 2.72 2.741
  mv "$dat.tmp" "$dat"
fi

python3 - "$out"/binder_response_*.dat <<'EOF'
import os, sys
for path in sys.argv[1:]:
    law = os.path.basename(path)[len("binder_response_"):-len(".dat")]
    rows = [l.split() for l in open(path) if not l.startswith("#")]
    for mix in ("cat3", "rep_sp5"):
        r = [(float(a[1]), float(a[3])) for a in rows if a[0] == mix and a[3] != "NA"]
        if len(r) < 3:
            print(f"{law}, {mix}: fewer than 3 points ran"); continue
        steps = ["%+.2f" % (r[i + 1][1] - r[i][1]) for i in range(len(r) - 1)]
        n = len(r); mx = sum(p for p, _ in r) / n; my = sum(y for _, y in r) / n
        sxx = sum((p - mx) ** 2 for p, _ in r)
        b = sum((p - mx) * (y - my) for p, y in r) / sxx
        res = sum((y - my - b * (p - mx)) ** 2 for p, y in r)
        se = (res / (n - 2) / sxx) ** 0.5
        rising = all(r[i + 1][1] > r[i][1] for i in range(n - 1))
        print(f"{law}, {mix}: steps per 0.25 % Pb {' '.join(steps)}; rising at every step: {'yes' if rising else 'no'}; "
              f"slope {0.5 * b:.2f} ± {0.5 * se:.2f} %Gmm per 0.5 % Pb (target 0.8-1.6)")
EOF

# The figure: one line per mix and law, against Pb − design Pb; the target band through
# each mix's design point of the first law (default when present).
laws=()
for f in "$out"/binder_response_*.dat; do
  l=${f##*/binder_response_}
  laws+=("${l%.dat}")
done
[ "${#laws[@]}" -gt 0 ] || exit 0
first=${laws[0]}
for l in "${laws[@]}"; do [ "$l" = default ] && first=default; done
y0() { awk -v m="$1" -v pb="$2" '$1 == m && $2 == pb { print $4 }' "$out/binder_response_$first.dat"; }
y_cat3=$(y0 cat3 6.00)
y_sp5=$(y0 rep_sp5 5.70)
{
  echo 'set terminal svg size 760,500 font "sans,12"'
  echo 'set output "binder_response.svg"'
  echo 'set xlabel "Pb − design Pb, % of mix"'
  echo 'set ylabel "Predicted %Gmm at N_{design} = 50 (mean ± SE)"'
  echo 'set key outside bottom center horizontal maxrows 3 font "sans,10"'
  echo 'set grid'
  echo 'set xrange [-0.85:0.85]'
  echo '# target band of issue 22: 0.8 and 1.6 %Gmm per 0.5 % Pb through the design point'
  echo 'lo(x, y) = abs(x) <= 0.75 ? y + 0.8 * x / 0.5 : 1/0'
  echo 'hi(x, y) = abs(x) <= 0.75 ? y + 1.6 * x / 0.5 : 1/0'
  echo 'set samples 200'
  printf 'plot '
  k=0
  for l in "${laws[@]}"; do
    # a dash style per law (the first law solid), and a line only for a mix the law ran
    if [ "$l" = "$first" ]; then dt=1; else k=$((k + 1)); dt=$((k + 3)); fi  # 3 is the target band
    for m in "cat3 6.0 1 Cat 3 N50" "rep_sp5 5.7 2 Rep. SP5"; do
      read -r key design lc name <<< "$m"
      grep -q "^$key " "$out/binder_response_$l.dat" || continue
      printf '"binder_response_%s.dat" using ($2 - %s):(strcol(1) eq "%s" ? $4 : 1/0):6 with yerrorlines lc %s dt %s lw 2 title "%s, %s law", \\\n     ' \
        "$l" "$design" "$key" "$lc" "$dt" "$name" "$l"
    done
  done
  if [ -n "$y_cat3" ] && [ -n "$y_sp5" ]; then
    printf 'lo(x, %s) lc 1 dt 3 title "0.8–1.6 %%Gmm per 0.5 %% Pb", hi(x, %s) lc 1 dt 3 notitle, ' "$y_cat3" "$y_cat3"
    printf 'lo(x, %s) lc 2 dt 3 notitle, hi(x, %s) lc 2 dt 3 notitle\n' "$y_sp5" "$y_sp5"
  else
    echo 'NaN notitle'
  fi
} > "$out/binder_response.gp"
if command -v gnuplot > /dev/null; then (cd "$out" && gnuplot binder_response.gp) && echo "wrote $out/binder_response.svg"; fi
