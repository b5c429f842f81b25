#!/usr/bin/env bash
# Mould-size study behind `mixtool dem predict --extrapolate-from` (docs/dem/validation.md):
# the Rep. SP5 mix (Table 5.9 gradation, Table 5.11 volumetrics) in single moulds of
# 300 / 1000 / 2000 / 4000 composite particles (D = 40 / 60 / 75 / 95 mm), seeds 1..3,
# and one specimen in the full 150 mm mould (about 16 000 particles, ~10 min on one
# thread). Prints %Gmm at N = 1..GYRATIONS per run, then the 1/D extrapolation to 150 mm
# from the 300 and 1000 particle moulds.
# Usage: bench/dem_mould_size.sh [mixtool] [gyrations=10] [threads=1] [full=1]
set -euo pipefail
mixtool=${1:-build/release/tools/mixtool}
gyrations=${2:-10}
threads=${3:-1}
full=${4:-1}
common=(dem predict --gradation datasets/sp5_gradations.csv --blend rep_sp5 --pb 5.7 --gsb 2.72 --gb 1.03
        --gmm 2.504 --gyrations "$gyrations" --threads "$threads" --format csv
        --stiffness-reduction 100 --fam-scale 2e6 --friction 0.165)  # the numerics the docs/dem/validation.md table was run with
here=${here:-$(cd "$(dirname "$0")" && pwd)}
# shellcheck source=dem_rows.sh
source "$here/dem_rows.sh"
echo "%Gmm at N = 1..$gyrations"
for n in 300 1000 2000 4000; do
  for seed in 1 2 3; do
    row "$n particles, seed $seed" --particles "$n" --seed "$seed" --replicates 1
  done
done
row "1/D law from 300,1000" --extrapolate-from 300,1000 --diameter-mm 150 --seed 1 --replicates 3
if [ "$full" = 1 ]; then
  row "150 mm mould, seed 1" --extrapolate-from none --diameter-mm 150 --seed 1 --replicates 1
fi
