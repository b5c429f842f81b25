#!/bin/bash
# Side by side: particle-steps per second of the mixtool DEM engine and of LAMMPS (Debian's
# `lammps` package, /usr/bin/lmp) on the same sphere deck, in one run, interleaved.
#   bench/dem_lammps.sh [BUILD_DIR=build/release] [REPEATS=3]
# The deck: the 1000 Hertz–Mindlin spheres of `dem-gyratory 1000 10 sphere 1 none` — Indiana
# Cat 3 coarse sizes (2.36–12.5 mm, uniform in d within 2.36–12.5 as an approximation of
# Table 5.3's retained fractions), ρ = 2650 kg/m³, E/100 = 0.29 GPa, ν = 0.2, e = 0.2,
# μ = 0.1266, a 52 mm cylinder with a floor, 10 g gravity — settled untimed, then timed for
# 20 000 steps at dt = 0.3 t_R of the smallest sphere (5.7e-6 s), one core each.
# LAMMPS: pair granular hertz/material + mindlin + tsuji damping (e = 0.2), fix
# wall/gran/region on the cylinder, neighbour skin 0.5 d_min as in the engine.
# mixtool's number is its "during compaction" rate (a servo-loaded, gyrating bed: more
# work per step than the settled bed LAMMPS times, so the comparison does not favour it).
set -euo pipefail
build=${1:-build/release}
repeats=${2:-3}
lmp=$(command -v lmp || true)
[ -x "$build/bench/dem-gyratory" ] || { echo "dem_lammps: build $build/bench/dem-gyratory first" >&2; exit 2; }
[ -n "$lmp" ] || { echo "dem_lammps: no lmp on PATH (apt-get install lammps)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
steps=20000
cat > "$work/deck.in" <<'EOF'
units           si
atom_style      sphere
boundary        f f f
newton          off
comm_modify     vel yes
region          box block -0.027 0.027 -0.027 0.027 -0.001 1.50
create_box      1 box
region          mould cylinder z 0 0 0.026 0 1.50 side in
region          fill cylinder z 0 0 0.0195 0.007 1.45 side in
lattice         sc 0.0127
create_atoms    1 region fill
group           all region box
variable        d atom 0.00236+random(0,1,4711)*(0.0125-0.00236)
set             group all diameter v_d
set             group all density 2650
pair_style      granular
pair_coeff      * * hertz/material 2.9e8 0.2 0.2 tangential mindlin NULL 1.0 0.1266 damping tsuji
fix             integrate all nve/sphere
fix             g all gravity 98.1 vector 0 0 -1
fix             wall all wall/gran/region granular hertz/material 2.9e8 0.2 0.2 tangential mindlin NULL 1.0 0.1266 damping tsuji region mould
neighbor        0.00118 bin
neigh_modify    delay 0 every 1 check yes
timestep        5.7e-6
compute         cn all contact/atom
compute         cnm all reduce ave c_cn
thermo_style    custom step atoms c_cnm
thermo          5000
run             40000
reset_timestep  0
EOF
echo "run ${steps}" >> "$work/deck.in"
natoms() { grep -o 'with [0-9]* atoms' "$1" | tail -1 | grep -o '[0-9]*'; }
for ((k = 1; k <= repeats; k++)); do
  OMP_NUM_THREADS=1 "$lmp" -in "$work/deck.in" -log "$work/log.lammps" -screen none
  loop=$(grep 'Loop time of' "$work/log.lammps" | tail -1)
  secs=$(echo "$loop" | awk '{print $4}')
  n=$(natoms "$work/log.lammps")
  cn=$(grep -B1 'Loop time of' "$work/log.lammps" | tail -2 | head -1 | awk '{print $3}')
  awk -v n="$n" -v s="$secs" -v t="$steps" -v c="$cn" 'BEGIN { printf "LAMMPS  %d spheres, %d steps: %.2f s, %.3g particle-steps/s, %.2f contacts per particle at the end\n", n, t, s, n * t / s, c }'
  OMP_NUM_THREADS=1 "$build/bench/dem-gyratory" 1000 10 sphere 1 none |
    awk '/contacts per particle/ { c = $0; sub(/.*builds, /, "", c) } /particle-steps\/s/ { sub(/.*overall, /, ""); print "mixtool 1000 spheres: " $0 ", " c }'
done
