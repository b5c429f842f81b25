// dem-gyratory: times the DEM engine on a gyratory specimen of the Indiana SP5 Cat 3
// gradation (Table 5.3) and prints particle-steps per second and wall time.
//   dem-gyratory [particles=1000] [gyrations=100] [shape=composite|sphere] [threads=2]
//                [lubrication=fam|newtonian|none] [diameter_mm=0] [fam_scale=2e6]
//                [roughness_fraction=0.05] [air_dilation=1] [tilt_deg=1.25] [bed_file]
// tilt_deg 0.1 (the smallest the settings accept) makes the timed phase a nearly static
// pressed bed; bed_file receives the last gyration's spheres and mould (bench/dem_lammps.sh).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "mix/dem/gyratory.hpp"
#include "mix/tasks/checkpoint.hpp"

int main(int argc, char** argv) {
  using namespace mix::dem;
  const std::size_t particles = argc > 1 ? std::size_t(std::atol(argv[1])) : 1000;
  const int gyrations = argc > 2 ? std::atoi(argv[2]) : 100;
  const std::string shape = argc > 3 ? argv[3] : "composite";
  const int threads = argc > 4 ? std::atoi(argv[4]) : 2;
  const std::string lub = argc > 5 ? argv[5] : "fam";
  const double diameter = argc > 6 ? std::atof(argv[6]) : 0.0;
  const double fam_scale = argc > 7 ? std::atof(argv[7]) : 2e6;
  const double roughness = argc > 8 ? std::atof(argv[8]) : 0.05;
  const double air = argc > 9 ? std::atof(argv[9]) : 1.0;
  const double tilt = argc > 10 ? std::atof(argv[10]) : 1.25;
  const std::string bed_file = argc > 11 ? argv[11] : "";

  const MixDesign mix = calibration_mix();  // Indiana Cat 3 N50
  GyratorySettings st;
  st.particles = particles;
  st.diameter_mm = diameter;
  st.gyrations = gyrations;
  st.threads = threads;
  st.stiffness_reduction = 100;  // the numerics of the 60 s target (E/100), not the prediction default
  st.dt_fraction = 0.3;          // the step of that target and of the LAMMPS deck (bench/dem_lammps.sh)
  st.fam_scale = fam_scale;
  // a speed measurement, not a prediction: E/100 overlaps 1.8 % of d on average and the
  // FAM-less skeleton packs past 100 %Gmm, so the run checks (issue 22) are off here
  st.checks.max_mean_overlap = st.checks.max_overlap = 1.0;
  st.checks.max_percent_gmm = 1e9;
  st.roughness_fraction = roughness;
  st.air_dilation = air;
  st.tilt_deg = tilt;
  GyrationSnapshot last;
  if (!bed_file.empty()) st.snapshot = [&](const GyrationSnapshot& s) { last = s; };
  // process CPU time at the start of compaction (its first progress call), for a rate that
  // a shared machine's load does not inflate as much as the wall time's
  std::clock_t cpu_compaction = -1;
  st.progress = [&](double, const std::string& phase) {
    if (cpu_compaction == std::clock_t(-1) && phase == "compaction") cpu_compaction = std::clock();
  };
  try {
    st.shape = parse_shape(shape);
    st.lubrication = parse_lubrication(lub);
    const auto r = simulate_gyratory(mix, st);
    const double cpu_c = double(std::clock() - cpu_compaction) / CLOCKS_PER_SEC;
    const double ps = double(r.particles) * double(r.steps) / r.wall_seconds;
    fmt::print("dem-gyratory: {} {} particles ({} spheres), D = {:.1f} mm, {} gyrations, {} thread(s), lubrication {}, "
               "tilt {:g}°\n", r.particles, shape, r.spheres, r.diameter_mm, gyrations, threads, lub, tilt);
    if (!bed_file.empty()) {
      // mould line (radius, plates, axis, pivot in m), then one sphere per line: x y z r (m)
      std::FILE* f = std::fopen(bed_file.c_str(), "w");
      if (!f) throw std::runtime_error("cannot write " + bed_file);
      fmt::print(f, "mould {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} dt {:.17g}\n",
                 last.mould_radius_m, last.z_bottom_m, last.z_top_m, last.axis[0], last.axis[1], last.axis[2],
                 last.pivot[0], last.pivot[1], last.pivot[2], r.dt_s);
      for (std::size_t k = 0; k < last.position.size(); ++k)
        fmt::print(f, "{:.17g} {:.17g} {:.17g} {:.17g}\n", last.position[k][0], last.position[k][1],
                   last.position[k][2], last.radius[k]);
      if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + bed_file);
    }
    fmt::print("  dt = {:.3g} s ({:.2g} t_R, t_R = {:.3g} s), {} steps ({} settling), one gyration = {:.3g} s simulated\n",
               r.dt_s, r.dt_s / r.rayleigh_time_s, r.rayleigh_time_s, r.steps, r.settle_steps, r.gyration_time_s);
    fmt::print("  I = {:.2e}, Iv = {:.2e}, mean overlap/d = {:.3f} %, max {:.2f} %\n", r.inertial_number,
               r.viscous_number, 100 * r.mean_overlap_ratio, 100 * r.max_overlap_ratio);
    fmt::print("  %Gmm: loose {:.2f}, N=0 {:.2f}", r.loose_percent_gmm, r.initial_percent_gmm);
    for (std::size_t i = 0; i < r.gyration.size(); ++i)
      if (r.gyration[i] == 1 || r.gyration[i] == 5 || r.gyration[i] == 10 || r.gyration[i] % 25 == 0)
        fmt::print(", N={} {:.2f}", r.gyration[i], r.percent_gmm[i]);
    {
      // every gyration's %Gmm, height and plate pressure, bit for bit (FNV-1a over their
      // bytes, mix::tasks::fingerprint): a speed change that keeps the numerics keeps this line
      std::string bytes;
      auto mix_in = [&](double v) {
        char b[sizeof v];
        std::memcpy(b, &v, sizeof v);
        bytes.append(b, sizeof v);
      };
      for (std::size_t i = 0; i < r.gyration.size(); ++i) {
        mix_in(r.percent_gmm[i]);
        mix_in(r.height_mm[i]);
        mix_in(r.pressure_kPa[i]);
      }
      fmt::print("\n  curve bits: FNV-1a {:016x}, last %Gmm {:.17g}", mix::tasks::fingerprint(bytes),
                 r.percent_gmm.empty() ? 0.0 : r.percent_gmm.back());
    }
    fmt::print("\n  pressure over the last gyration: mean {:.1f} kPa, rms deviation {:.1f} kPa\n",
               r.pressure_kPa.back(), r.pressure_rms_kPa.back());
    fmt::print("  implicit lubrication: {:.1f} CG iterations per step\n", r.lubrication_iterations);
    const double tc = r.wall_seconds - r.settle_wall_seconds;
    const double psc = double(r.particles) * double(r.steps - r.settle_steps) / tc;
    fmt::print("  {} neighbour-list builds, {:.2f} contacts per particle during compaction\n", r.rebuilds,
               r.contacts_per_particle);
    fmt::print("  wall time {:.2f} s ({:.2f} s preparation, {:.2f} s compaction), {:.3g} particle-steps/s overall, "
               "{:.3g} during compaction\n", r.wall_seconds, r.settle_wall_seconds, tc, ps, psc);
    fmt::print("  compaction CPU time {:.2f} s, {:.3g} particle-steps per CPU second\n", cpu_c,
               double(r.particles) * double(r.steps - r.settle_steps) / cpu_c);
  } catch (const std::exception& e) {
    fmt::print(stderr, "dem-gyratory: {}\n", e.what());
    return 1;
  }
  return 0;
}
