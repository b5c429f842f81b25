#!/usr/bin/env python3
"""Writes the example laboratory project's raw data (synthetic, not measured).

    python3 examples/lab-project/make_data.py   # rewrites the CSV files beside this script

A fictitious laboratory compares four 12.5 mm surface mixtures: a control, 25 % and
40 % RAP, and a polymer-modified binder. The numbers are drawn from the models below
with a fixed seed, so the files are the same on every run (Python's random module is
stable across versions for random() and gauss()). Standard library only.

- rut_depth.csv      Hamburg wheel-tracking rut depth, mm, at 20,000 passes: 4 replicates
                     per mix at 45 and 50 C (raw replicates: `mixtool anova rut_depth.csv`).
- its_summary.csv    indirect tensile strength, kPa: mean, sample SD and n per mix (summary rows).
- ideal_ct.csv       IDEAL-CT per specimen: air voids, CT index, fracture energy.
- volumetrics.csv    three gyratory specimens per mix: Gmm, Gmb, Pb, Gb, Gsb, P0.075.
- compaction.csv     gyratory heights every gyration to Nmax = 160 (0.1 mm resolution).
- estar.csv          |E*| sweeps (AASHTO T 378): 4 temperatures x 6 frequencies x 2 replicates.
"""
import csv
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
rng = random.Random(20261224)
MIXES = ["Control", "RAP25", "RAP40", "Polymer"]


def write(name, header, rows):
    with open(os.path.join(HERE, name), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)


# Hamburg rut depth: mix mean at 45 C, +1.6 mm at 50 C, replicate SD 0.45 mm.
rut_mean = {"Control": 4.2, "RAP25": 4.9, "RAP40": 6.1, "Polymer": 2.5}
rows = []
for mix in MIXES:
    for temp in (45, 50):
        for rep in range(1, 5):
            v = rut_mean[mix] + (1.6 if temp == 50 else 0.0) + rng.gauss(0, 0.45)
            rows.append([mix, temp, rep, f"{v:.2f}"])
write("rut_depth.csv", ["mix", "temperature_C", "replicate", "rut_depth_mm"], rows)

# Indirect tensile strength summaries (n = 6 per mix).
its_mean = {"Control": 1015, "RAP25": 1110, "RAP40": 1185, "Polymer": 1050}
rows = []
for mix in MIXES:
    xs = [its_mean[mix] + rng.gauss(0, 60) for _ in range(6)]
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))
    rows.append([mix, len(xs), f"{m:.1f}", f"{sd:.1f}"])
write("its_summary.csv", ["mix", "n", "its_kPa_mean", "its_kPa_sd"], rows)

# IDEAL-CT: CT index falls with air voids and RAP content; Gf follows CT index.
ct_base = {"Control": 95, "RAP25": 70, "RAP40": 48, "Polymer": 130}
rows = []
for mix in MIXES:
    for rep in range(1, 6):
        va = 7.0 + rng.gauss(0, 0.5)
        ct = ct_base[mix] * math.exp(-0.12 * (va - 7.0)) * math.exp(rng.gauss(0, 0.12))
        gf = 7200 + 18 * ct + rng.gauss(0, 350)
        rows.append([mix, f"{mix}-{rep}", f"{va:.1f}", f"{ct:.1f}", f"{gf:.0f}"])
write("ideal_ct.csv", ["mix", "specimen", "air_voids_pct", "ct_index", "fracture_energy_J_m2"], rows)

# Volumetrics: Gse from the blend, Gmm from Gse, Pb and Gb (AASHTO R 35); Gmb at the
# specimen's air voids. RAP40's aggregate absorbs more and its VMA falls short.
design = {  # Pb %, Gse, Gse - Gsb, P0.075 %, target Va %
    "Control": (5.6, 2.745, 0.035, 5.0, 4.0),
    "RAP25": (5.4, 2.752, 0.040, 5.4, 4.1),
    "RAP40": (5.1, 2.760, 0.030, 6.1, 3.7),
    "Polymer": (5.7, 2.742, 0.035, 4.8, 4.0),
}
gb = 1.030
rows = []
for mix in MIXES:
    pb, gse, absorption, p0075, va_target = design[mix]
    for rep in range(1, 4):
        gmm = 100 / ((100 - pb) / gse + pb / gb)
        gmm += rng.gauss(0, 0.002)
        va = va_target + rng.gauss(0, 0.25)
        gmb = gmm * (1 - va / 100)
        rows.append([f"{mix}-{rep}", mix, f"{gmm:.3f}", f"{gmb:.3f}", f"{pb:.1f}", f"{gb:.3f}",
                     f"{gse - absorption:.3f}", f"{p0075:.1f}"])
write("volumetrics.csv", ["specimen", "mix", "gmm", "gmb", "pb_pct", "gb", "gsb", "p0075_pct"], rows)

# Gyratory compaction (AASHTO T 312, 150 mm mould): %Gmm(N) = a + k log10 N, heights
# h = mass / (Gmb(N) * area), recorded to 0.1 mm; the measured final Gmb is the
# estimate at Nmax raised by the specimen's correction (about 1.5 %).
rows = []
area_cm2 = math.pi * 7.5 ** 2
for mix, a, k in (("Control", 83.0, 6.50), ("RAP40", 83.6, 6.55), ("Polymer", 82.6, 6.60)):
    gmm = {"Control": 2.520, "RAP40": 2.536, "Polymer": 2.514}[mix]
    mass = 4700.0 + rng.gauss(0, 5)
    corr = 1.015 + rng.gauss(0, 0.002)
    gmb_160_est = (a + k * math.log10(160)) / 100 * gmm / corr
    for n in range(1, 161):
        pct = (a + k * math.log10(n)) / corr
        gmb_est = pct / 100 * gmm
        h_mm = 10 * mass / (gmb_est * area_cm2)
        rows.append([f"{mix}-G1", n, f"{h_mm:.1f}", f"{mass:.1f}", "150", f"{gmm:.3f}",
                     f"{gmb_160_est * corr:.3f}"])
write("compaction.csv", ["specimen", "gyration", "height_mm", "mass_g", "diameter_mm", "gmm", "gmb_final"], rows)

# |E*| (MPa): sigmoid log|E*| = delta + alpha / (1 + exp(beta + gamma log fr)), second-
# order polynomial shift log aT = a1 (T - 21.1) + a2 (T - 21.1)^2; 4 % replicate scatter.
curves = {"Control": (1.75, 2.70, -1.05, -0.55), "Polymer": (1.95, 2.45, -0.90, -0.50)}
a1, a2 = -0.140, 0.0006
rows = []
for mix, (delta, alpha, beta, gamma) in curves.items():
    for temp in (4.4, 21.1, 37.8, 54.4):
        log_at = a1 * (temp - 21.1) + a2 * (temp - 21.1) ** 2
        for f in (25, 10, 5, 1, 0.5, 0.1):
            log_e = delta + alpha / (1 + math.exp(beta + gamma * (math.log10(f) + log_at)))
            for rep in (1, 2):
                e = 10 ** log_e * math.exp(rng.gauss(0, 0.04))
                rows.append([mix, temp, f, rep, f"{e:.0f}"])
write("estar.csv", ["mix", "temperature_C", "frequency_Hz", "replicate", "estar_MPa"], rows)
