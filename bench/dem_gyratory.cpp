// dem-gyratory: times the DEM engine on a gyratory specimen of the Indiana SP5 Cat 3
// gradation (Table 5.3) and prints particle-steps per second and wall time.
//   dem-gyratory [particles=1000] [gyrations=100] [shape=composite|sphere] [threads=2]
//                [lubrication=fam|newtonian|none] [diameter_mm=0] [fam_scale=2e6]
//                [roughness_fraction=0.05] [air_dilation=1]
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "mix/dem/gyratory.hpp"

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

  MixDesign mix;
  mix.gradation.size_mm = {12.5, 9.5, 6.3, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075};
  mix.gradation.percent_passing = {100.0, 95.6, 71.7, 60.1, 38.1, 24.6, 16.1, 9.5, 5.3, 4.0};
  mix.pb_pct = 6.0;
  mix.gsb = 2.692;
  mix.gb = 1.03;
  mix.gmm = 2.537;
  GyratorySettings st;
  st.particles = particles;
  st.diameter_mm = diameter;
  st.gyrations = gyrations;
  st.shape = shape == "sphere" ? Shape::sphere : Shape::composite;
  st.threads = threads;
  st.stiffness_reduction = 100;  // the numerics of the 60 s target (E/100), not the prediction default
  st.fam_scale = fam_scale;
  // a speed measurement, not a prediction: E/100 overlaps 1.8 % of d on average and the
  // FAM-less skeleton packs past 100 %Gmm, so the run checks (issue 22) are off here
  st.checks.max_mean_overlap = st.checks.max_overlap = 1.0;
  st.checks.max_percent_gmm = 1e9;
  st.roughness_fraction = roughness;
  st.air_dilation = air;
  st.lubrication = lub == "none" ? LubricationModel::none
                   : lub == "newtonian" ? LubricationModel::newtonian : LubricationModel::fam;
  try {
    const auto r = simulate_gyratory(mix, st);
    const double ps = double(r.particles) * double(r.steps) / r.wall_seconds;
    fmt::print("dem-gyratory: {} {} particles ({} spheres), D = {:.1f} mm, {} gyrations, {} thread(s), lubrication {}\n",
               r.particles, shape, r.spheres, r.diameter_mm, gyrations, threads, lub);
    fmt::print("  dt = {:.3g} s ({:.2g} t_R, t_R = {:.3g} s), {} steps ({} settling), one gyration = {:.3g} s simulated\n",
               r.dt_s, r.dt_s / r.rayleigh_time_s, r.rayleigh_time_s, r.steps, r.settle_steps, r.gyration_time_s);
    fmt::print("  I = {:.2e}, Iv = {:.2e}, mean overlap/d = {:.3f} %, max {:.2f} %\n", r.inertial_number,
               r.viscous_number, 100 * r.mean_overlap_ratio, 100 * r.max_overlap_ratio);
    fmt::print("  %Gmm: loose {:.2f}, N=0 {:.2f}", r.loose_percent_gmm, r.initial_percent_gmm);
    for (std::size_t i = 0; i < r.gyration.size(); ++i)
      if (r.gyration[i] == 1 || r.gyration[i] == 5 || r.gyration[i] == 10 || r.gyration[i] % 25 == 0)
        fmt::print(", N={} {:.2f}", r.gyration[i], r.percent_gmm[i]);
    fmt::print("\n  pressure over the last gyration: mean {:.1f} kPa, rms deviation {:.1f} kPa\n",
               r.pressure_kPa.back(), r.pressure_rms_kPa.back());
    fmt::print("  implicit lubrication: {:.1f} CG iterations per step\n", r.lubrication_iterations);
    const double tc = r.wall_seconds - r.settle_wall_seconds;
    const double psc = double(r.particles) * double(r.steps - r.settle_steps) / tc;
    fmt::print("  {} neighbour-list builds, {:.2f} contacts per particle during compaction\n", r.rebuilds,
               r.contacts_per_particle);
    fmt::print("  wall time {:.2f} s ({:.2f} s preparation, {:.2f} s compaction), {:.3g} particle-steps/s overall, "
               "{:.3g} during compaction\n", r.wall_seconds, r.settle_wall_seconds, tc, ps, psc);
  } catch (const std::exception& e) {
    fmt::print(stderr, "dem-gyratory: {}\n", e.what());
    return 1;
  }
  return 0;
}
