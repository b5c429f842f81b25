#!/bin/bash
# Side by side, in one run, interleaved, one core each: particle-steps per second of the
# mixtool DEM engine and of LAMMPS (Debian's `lammps` package, /usr/bin/lmp) on the same
# pressed bed of 1000 spheres.
#   bench/dem_lammps.sh [BUILD_DIR=build/release] [REPEATS=3]    (GYRATIONS=10 to change the timed length)
# The deck: the 1000 Hertz–Mindlin spheres of `dem-gyratory 1000 10 sphere 1 none` — the
# coarse aggregate of Indiana Cat 3 (Table 5.3, retained on 2.36 mm, 2.36–12.5 mm),
# ρ = 2650 kg/m³, E/100 = 0.29 GPa, ν = 0.2, e = 0.2, μ = 0.1266 (walls 0.1), a 52.1 mm mould,
# dt = 0.3 t_R of the smallest sphere (5.73e-6 s), neighbour skin 0.5 d_min, 1 g.
# Each repeat runs, one after the other:
#   1. mixtool, gyrating: `dem-gyratory 1000 10 sphere 1 none` — settled (untimed), then the
#      timed compaction: the bottom plate servoed to 600 kPa (ramp and hold, half a
#      gyration) and 10 gyrations of the mould at 1.25°;
#   2. mixtool, static: the same with the tilt at 0.1° (the smallest the settings accept),
#      i.e. a servo-pressed bed that barely shears — the phase LAMMPS can run as well; it
#      writes its bed (spheres and plates at the last gyration) for step 3;
#   3. LAMMPS on that very bed: the same 1000 spheres at the engine's positions (rotated
#      0.1° to a vertical mould), the plates fixed where the engine's servo left them (the
#      bed carries the 600 kPa load: the script prints LAMMPS's plate pressure), pair
#      granular hertz/material + mindlin + tsuji damping limited to repulsion (as the
#      engine's), fix wall/gran zplane + zcylinder; an untimed settle of 2000 steps, then
#      timed for as many steps as the engine's compaction.
# Contacts per particle (particle–particle, 2 × contacts / N) are printed for both, as
# averages over the timed steps. Rates are wall-clock over the timed steps only.
set -euo pipefail
build=${1:-build/release}
repeats=${2:-3}
gyrations=${GYRATIONS:-10}
lmp=$(command -v lmp || true)
gyr="$build/bench/dem-gyratory"
[ -x "$gyr" ] || { echo "dem_lammps: build $gyr first (cmake --build $build --target dem-gyratory)" >&2; exit 2; }
[ -n "$lmp" ] || { echo "dem_lammps: no lmp on PATH (apt-get install lammps)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1
echo "dem_lammps: $(getconf _NPROCESSORS_ONLN) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the start, $repeats repeats, $gyrations gyrations"

# mixtool: prints "wall_rate cpu_rate contacts steps" of the compaction (the timed phase)
engine() {
  "$gyr" 1000 "$gyrations" sphere 1 none 0 2e6 0.05 1 "$@" > "$work/engine.out"
  awk '/ steps \(/ { for (i = 1; i <= NF; i++) { if ($(i + 1) == "steps") all = $i; if ($(i + 1) == "settling),") s = substr($i, 2) } }
       /contacts per particle/ { for (i = 1; i <= NF; i++) if ($(i + 1) == "contacts") c = $i }
       /during compaction/ { r = $(NF - 2) }
       /per CPU second/ { u = $(NF - 4) }
       END { print r, u, c, all - s }' "$work/engine.out"
}

# the engine's bed (mould line, then x y z r) as a LAMMPS data file, rotated about the
# mould's pivot so that its axis is z; the mould (radius, plates) to mould.txt
bed_to_data() {
  awk -v mould="$work/mould.txt" '
    NR == 1 { rc = $2; zb = $3; zt = $4; ax = $5; ay = $6; az = $7; px = $8; py = $9; pz = $10; next }
    { n++; x[n] = $1; y[n] = $2; z[n] = $3; r[n] = $4 }
    END {
      s = sqrt(ax * ax + ay * ay); c = az; kx = s > 0 ? ay / s : 0; ky = s > 0 ? -ax / s : 0  # k = a × z / |a × z|
      printf "LAMMPS data: the mixtool bed\n\n%d atoms\n1 atom types\n", n
      printf "%.12g %.12g xlo xhi\n%.12g %.12g ylo yhi\n%.12g %.12g zlo zhi\n\nAtoms # sphere\n\n", -rc - 1e-3, rc + 1e-3, -rc - 1e-3, rc + 1e-3, zb - 1e-3, zt + 1e-3
      for (i = 1; i <= n; i++) {  # Rodrigues rotation taking the axis a to z
        vx = x[i] - px; vy = y[i] - py; vz = z[i] - pz; kv = kx * vx + ky * vy
        rx = vx * c + ky * vz * s + kx * kv * (1 - c); ry = vy * c - kx * vz * s + ky * kv * (1 - c)
        rz = vz * c + (kx * vy - ky * vx) * s
        printf "%d 1 %.12g 2650 %.12g %.12g %.12g\n", i, 2 * r[i], rx + px, ry + py, rz + pz
      }
      printf "%.17g %.17g %.17g\n", rc, zb, zt > mould
    }' "$1" > "$work/bed.data"
}

# LAMMPS: prints "wall_rate cpu_rate contacts top_kPa bottom_kPa" of the timed run (CPU
# time = loop time × LAMMPS's "% CPU use")
lammps() {
  local steps=$1 dt=$2 skin=$3 rc zb zt
  read -r rc zb zt < "$work/mould.txt"
  local law="hertz/material 2.9e8 0.2 0.2 tangential mindlin NULL 1.0"
  cat > "$work/deck.in" <<EOF
units           si
atom_style      sphere
boundary        f f f
newton          off
comm_modify     vel yes
read_data       $work/bed.data
pair_style      granular
pair_coeff      * * $law 0.1266 damping tsuji limit_damping
fix             integrate all nve/sphere
fix             g all gravity 9.81 vector 0 0 -1
fix             plates all wall/gran granular $law 0.1 damping tsuji limit_damping zplane $zb $zt contacts
fix             mould all wall/gran granular $law 0.1 damping tsuji limit_damping zcylinder $rc
neighbor        $skin bin
neigh_modify    delay 0 every 1 check yes
timestep        $dt
compute         cn all contact/atom
compute         cnm all reduce ave c_cn
variable        ftop atom (z>0.5*($zb+$zt))*f_plates[4]
variable        fbot atom (z<0.5*($zb+$zt))*f_plates[4]
compute         ft all reduce sum v_ftop
compute         fb all reduce sum v_fbot
variable        ptop equal -c_ft/(PI*$rc*$rc)/1000
variable        pbot equal c_fb/(PI*$rc*$rc)/1000
thermo_style    custom step c_cnm v_ptop v_pbot
thermo          500
run             2000
reset_timestep  0
run             $steps
EOF
  "$lmp" -in "$work/deck.in" -log "$work/log.lammps" -screen none
  awk -v n=1000 -v steps="$steps" '
    /^Step/ { k++; next }
    /^Loop time of/ { if (k == 2) secs = $4; next }
    /% CPU use/ { if (k == 2 && cpu == "") cpu = $1 + 0; next }
    k == 2 && secs == "" && $1 ~ /^[0-9]+$/ && NF == 4 { c += $2; pt += $3; pb += $4; m++ }
    END { printf "%.4g %.4g %.3f %.1f %.1f\n", n * steps / secs, n * steps / (secs * cpu / 100), c / m, pt / m, pb / m }' "$work/log.lammps"
}

: > "$work/rates"
for ((k = 1; k <= repeats; k++)); do
  read -r r1 u1 c1 s1 < <(engine 1.25)
  printf "mixtool gyrating 1.25°: %.3g particle-steps/s (%.3g per CPU s) over %d steps, %.2f contacts per particle\n" "$r1" "$u1" "$s1" "$c1"
  read -r r2 u2 c2 s2 < <(engine 0.1 "$work/bed.txt")
  printf "mixtool static 0.1°:    %.3g particle-steps/s (%.3g per CPU s) over %d steps, %.2f contacts per particle\n" "$r2" "$u2" "$s2" "$c2"
  bed_to_data "$work/bed.txt"
  dt=$(head -1 "$work/bed.txt" | awk '{ print $NF }')
  skin=$(awk 'NR > 1 { d = 2 * $4; if (m == "" || d < m) m = d } END { printf "%.6g", 0.5 * m }' "$work/bed.txt")
  read -r r3 u3 c3 pt pb < <(lammps "$s2" "$dt" "$skin")
  printf "LAMMPS static, fixed plates: %.3g particle-steps/s (%.3g per CPU s) over %d steps, %.2f contacts per particle, plates %.0f / %.0f kPa (top / bottom)\n" \
    "$r3" "$u3" "$s2" "$c3" "$pt" "$pb"
  echo "$r1 $r2 $r3 $u1 $u2 $u3 $c2 $c3" >> "$work/rates"
done
echo "dem_lammps: load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
median() { sort -g -k"$1" "$work/rates" | awk -v c="$1" '{ a[NR] = $c } END { print a[int((NR + 1) / 2)] }'; }
awk -v k="$repeats" -v g="$(median 1)" -v s="$(median 2)" -v l="$(median 3)" -v ug="$(median 4)" -v us="$(median 5)" \
  -v ul="$(median 6)" '{ cs += $7; cl += $8 } END {
  printf "median of %d repeats, wall:    mixtool static %.3g, gyrating %.3g, LAMMPS %.3g particle-steps/s; mixtool/LAMMPS %.2f (static), %.2f (gyrating)\n", k, s, g, l, s / l, g / l
  printf "median of %d repeats, CPU:     mixtool static %.3g, gyrating %.3g, LAMMPS %.3g particle-steps/s; mixtool/LAMMPS %.2f (static), %.2f (gyrating)\n", k, us, ug, ul, us / ul, ug / ul
  printf "contacts per particle over the timed steps: mixtool static %.2f, LAMMPS %.2f (%+.1f %%)\n", cs / NR, cl / NR, 100 * (cl / cs - 1) }' "$work/rates"
