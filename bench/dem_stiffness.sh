#!/usr/bin/env bash
# Stiffness study behind the default `--stiffness-reduction 5` (docs/dem/validation.md): the
# same Rep. SP5 specimens (Table 5.9 gradation, Table 5.11 volumetrics; 300 composite
# particles, seeds 1..2, the loose specimen prepared with fixed numerics) compacted with
# Young's modulus divided by 100, 50, 25, 12.5, 6.25, 4, 2 and 1 (the full 29 GPa).
# Prints %Gmm at N = 1..GYRATIONS per run; the full-modulus row is the reference.
# Usage: bench/dem_stiffness.sh [mixtool] [gyrations=10] [threads=1]
set -euo pipefail
mixtool=${1:-build/release/tools/mixtool}
gyrations=${2:-10}
threads=${3:-1}
common=(dem predict --gradation datasets/sp5_gradations.csv --blend rep_sp5 --pb 5.7 --gsb 2.72 --gb 1.03
        --gmm 2.504 --gyrations "$gyrations" --particles 300 --threads "$threads" --format csv
        --fam-scale 2e6 --friction 0.165)  # the E/100 calibration the study was run with
here=${here:-$(cd "$(dirname "$0")" && pwd)}
# shellcheck source=dem_rows.sh
source "$here/dem_rows.sh"
echo "%Gmm at N = 1..$gyrations"
for reduction in 100 50 25 12.5 6.25 4 2 1; do
  for seed in 1 2; do
    row "E/$reduction, seed $seed" --stiffness-reduction "$reduction" --seed "$seed" --replicates 1
  done
done
