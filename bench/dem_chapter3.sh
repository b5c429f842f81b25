#!/usr/bin/env bash
# The report's Chapter 3 trial simulations (Section 3.2) with the simple viscous fluid
# (Eqs 3.3-3.4) and uniform spheres r = 1.0 +/- 0.2 mm: Fig 3.4 (chamber size D = 7.07, 10,
# 14.1, 20 d_max, d_max = 2.4 mm) and Fig 3.5 (friction mu = 0.01 ... 0.8 at D = 10 d_max).
# Prints %Gmm at N = 1..GYRATIONS per run. The 20 d_max mould has ~14 000 spheres (minutes).
# Usage: bench/dem_chapter3.sh [mixtool] [gyrations=6] [threads=1] [sizes="7.07 10 14.1 20"]
set -euo pipefail
mixtool=${1:-build/release/tools/mixtool}
gyrations=${2:-6}
threads=${3:-1}
sizes=${4:-"7.07 10 14.1 20"}
here=$(cd "$(dirname "$0")" && pwd)
common=(dem predict --gradation "$here/chapter3_uniform_gradation.csv" --cut-mm 1.6 --pb 5 --gsb 2.65 --gb 1.03
        --gmm 2.4567 --gyrations "$gyrations" --shape sphere --lubrication newtonian --replicates 1
        --threads "$threads" --stiffness-reduction 100 --format csv)  # the trial numerics of the tests
here=${here:-$(cd "$(dirname "$0")" && pwd)}
# shellcheck source=dem_rows.sh
source "$here/dem_rows.sh"
echo "Fig 3.4: %Gmm at N = 1..$gyrations by chamber size (mu = 0.165)"
for k in $sizes; do
  row "D = $k d_max" --diameter-mm "$(awk -v k="$k" 'BEGIN { print k * 2.4 }')" --friction 0.165
done
echo "Fig 3.5: %Gmm at N = 1..$gyrations by friction (D = 10 d_max = 24 mm)"
for mu in 0.01 0.05 0.1 0.2 0.6 0.8; do
  row "mu = $mu" --diameter-mm 24 --friction "$mu"
done
