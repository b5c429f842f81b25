#include "mix/dem/gyratory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include "engine.hpp"
#include "mix/error.hpp"
#include "mix/fit.hpp"
#include "mix/packing.hpp"

namespace mix::dem {

namespace {
constexpr double pi = std::numbers::pi;

// One gyration's duration in the run's compressed time (a 60/rpm s gyration lasts 1/k of
// it), and the specimen's gyratory shear rate θ·2π/T_gyr at tilt θ (rad): the mean field
// of Eqs 3.7 and 3.9.
double gyration_time_s(double rpm, double time_compression) { return 60.0 / rpm / time_compression; }
double gyratory_shear_rate(double tilt_rad, double gyration_s) { return tilt_rad * 2.0 * pi / gyration_s; }

std::array<double, 4> random_quaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::array<double, 4> q{n(rng), n(rng), n(rng), n(rng)};
  const double s = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (auto& v : q) v /= s;
  return q;
}

// Random sequential placement of bounding spheres in a cylinder column (loose state).
std::vector<std::array<double, 3>> place_loose(const std::vector<double>& bound_r, double rc, double phi_target,
                                               std::mt19937_64& rng) {
  const std::size_t n = bound_r.size();
  double vol = 0, rmax = 0;
  for (double r : bound_r) {
    vol += 4.0 / 3.0 * pi * r * r * r;
    rmax = std::max(rmax, r);
  }
  if (rc <= 1.05 * rmax) throw InputError("DEM: the mould is narrower than the largest particle");
  double height = vol / (phi_target * pi * rc * rc) + 2 * rmax;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return bound_r[a] > bound_r[b]; });
  std::vector<std::array<double, 3>> pos(n);
  const double cell = 2 * rmax;
  const long nxy = long(2 * rc / cell) + 1;
  std::vector<std::vector<std::size_t>> grid;
  long nz = 0;
  auto cell_of = [&](const std::array<double, 3>& p) {
    const long ix = std::clamp(long((p[0] + rc) / cell), 0L, nxy - 1), iy = std::clamp(long((p[1] + rc) / cell), 0L, nxy - 1);
    const long iz = std::clamp(long(p[2] / cell), 0L, nz - 1);
    return std::array<long, 3>{ix, iy, iz};
  };
  auto regrid = [&](std::size_t placed) {
    nz = long(height / cell) + 2;
    grid.assign(std::size_t(nxy * nxy * nz), {});
    for (std::size_t k = 0; k < placed; ++k) {
      const auto c = cell_of(pos[order[k]]);
      grid[std::size_t((c[2] * nxy + c[1]) * nxy + c[0])].push_back(order[k]);
    }
  };
  regrid(0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    const double r = bound_r[i];
    bool ok = false;
    for (int attempt = 0; !ok; ++attempt) {
      if (attempt > 0 && attempt % 300 == 0) {
        height *= 1.1;
        regrid(k);
      }
      const double rr = (rc - r) * std::sqrt(u(rng)), th = 2 * pi * u(rng);
      const std::array<double, 3> p{rr * std::cos(th), rr * std::sin(th), r + (height - 2 * r) * u(rng)};
      const auto c = cell_of(p);
      ok = true;
      for (long dz = -1; dz <= 1 && ok; ++dz)
        for (long dy = -1; dy <= 1 && ok; ++dy)
          for (long dx = -1; dx <= 1 && ok; ++dx) {
            const long jx = c[0] + dx, jy = c[1] + dy, jz = c[2] + dz;
            if (jx < 0 || jy < 0 || jz < 0 || jx >= nxy || jy >= nxy || jz >= nz) continue;
            for (std::size_t j : grid[std::size_t((jz * nxy + jy) * nxy + jx)]) {
              const double ddx = p[0] - pos[j][0], ddy = p[1] - pos[j][1], ddz = p[2] - pos[j][2];
              const double lim = r + bound_r[j];
              if (ddx * ddx + ddy * ddy + ddz * ddz < lim * lim) {
                ok = false;
                break;
              }
            }
          }
      if (ok) {
        pos[i] = p;
        grid[std::size_t((c[2] * nxy + c[1]) * nxy + c[0])].push_back(i);
      }
    }
  }
  return pos;
}

double max_speed(const Engine& e) {
  double v2 = 0;
  for (std::size_t b = 0; b < e.bodies(); ++b) {
    const auto v = e.velocity(b);
    v2 = std::max(v2, v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  }
  return std::sqrt(v2);
}

double rms_speed(const Engine& e) {
  double v2 = 0;
  for (std::size_t b = 0; b < e.bodies(); ++b) {
    const auto v = e.velocity(b);
    v2 += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  }
  return std::sqrt(v2 / double(std::max<std::size_t>(1, e.bodies())));
}

// The checks of issue 22 at the end of each gyration: stop a run whose numbers cannot be
// trusted, saying which check failed and what to change.
void check_gyration(const GyratoryResult& r, const RunChecks& c, const GyratorySettings& st, double mean_overlap,
                    double max_overlap) {
  const int n = r.gyration.back();
  const double p = r.pressure_kPa.back(), target = st.pressure_kPa;
  if (!(std::fabs(p - target) <= c.pressure_tolerance * target))
    throw NumericalError(fmt::format(
        "DEM check failed: the plate pressure averaged {:.1f} kPa over gyration {}, more than {:g} % off the {:g} kPa "
        "target (the servo cannot hold the load); lower time_compression (now {:g}) or stiffness_reduction (now {:g})",
        p, n, 100 * c.pressure_tolerance, target, st.time_compression, st.stiffness_reduction));
  if (!(mean_overlap <= c.max_mean_overlap) || !(max_overlap <= c.max_overlap))
    throw NumericalError(fmt::format(
        "DEM check failed: the particle overlaps reach {:.2f} % of d on average and {:.1f} % at most by gyration {} "
        "(limits {:g} % and {:g} %): the particles are too soft; lower stiffness_reduction (now {:g})",
        100 * mean_overlap, 100 * max_overlap, n, 100 * c.max_mean_overlap, 100 * c.max_overlap, st.stiffness_reduction));
  if (!(r.percent_gmm.back() <= c.max_percent_gmm))
    throw NumericalError(fmt::format(
        "DEM check failed: the specimen reached {:.2f} %Gmm at gyration {}, denser than voidless mix (not physical): the "
        "FAM volume is not conserved with these settings; use lubrication = fam with air_dilation > 0",
        r.percent_gmm.back(), n));
}

GyrationSnapshot make_snapshot(const Engine& e, int gyr, const GyratoryResult& res, double t) {
  GyrationSnapshot s;
  s.gyration = gyr;
  s.time_s = t;
  s.percent_gmm = res.percent_gmm.back();
  s.height_mm = res.height_mm.back();
  s.plate_pressure_kPa = res.pressure_kPa.back();
  const Mould& mo = e.mould();
  s.mould_radius_m = mo.radius;
  s.z_bottom_m = mo.z_bottom;
  s.z_top_m = mo.z_top;
  s.axis = mo.axis;
  s.pivot = mo.pivot;
  const auto contacts = e.body_contacts();
  const auto gaps = e.body_min_gaps();
  const std::size_t n = e.spheres();
  s.position.resize(n);
  s.radius.resize(n);
  s.particle.resize(n);
  s.velocity.resize(n);
  s.contacts.resize(n);
  s.fam_gap_m.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t b = e.sphere_body(k);
    s.position[k] = e.sphere_position(k);
    s.radius[k] = e.sphere_radius(k);
    s.particle[k] = e.body_id(b);
    s.velocity[k] = e.velocity(b);
    s.contacts[k] = contacts[b];
    s.fam_gap_m[k] = gaps[b];
  }
  return s;
}

double top_of_bed(const Engine& e) {
  double z = -1e300;
  for (std::size_t s = 0; s < e.spheres(); ++s) z = std::max(z, e.sphere_position(s)[2] + e.sphere_radius(s));
  return z;
}
}  // namespace

MixDesign calibration_mix() {
  MixDesign mix;
  mix.gradation.size_mm = {12.5, 9.5, 6.3, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075};
  mix.gradation.percent_passing = {100.0, 95.6, 71.7, 60.1, 38.1, 24.6, 16.1, 9.5, 5.3, 4.0};
  mix.pb_pct = 6.0;
  mix.gsb = 2.692;
  mix.gb = 1.03;
  mix.gmm = 2.537;
  return mix;
}

MixVolumes mix_volumes(const MixDesign& mix) {
  if (!(mix.pb_pct > 0 && mix.pb_pct < 20)) throw InputError(fmt::format("pb_pct {} %: binder content must be in (0, 20) % of the mix", mix.pb_pct));
  if (!(mix.gsb > 1.5 && mix.gsb < 4)) throw InputError(fmt::format("gsb {}: aggregate bulk specific gravity must be in (1.5, 4)", mix.gsb));
  if (!(mix.gb > 0.8 && mix.gb < 1.3)) throw InputError(fmt::format("gb {}: binder specific gravity must be in (0.8, 1.3)", mix.gb));
  if (!(mix.gmm > 1.5 && mix.gmm < 4)) throw InputError(fmt::format("gmm {}: maximum specific gravity must be in (1.5, 4)", mix.gmm));
  MixVolumes v;
  const double passing = percent_passing_at(mix.gradation, mix.coarse_cut_mm);
  v.coarse_fraction_of_aggregate = 1.0 - passing / 100.0;
  const double ps = 100.0 - mix.pb_pct;
  v.v_ca = ps * v.coarse_fraction_of_aggregate / mix.gsb;
  v.v_fam = 100.0 / mix.gmm - v.v_ca;
  v.v_binder = mix.pb_pct / mix.gb;
  if (v.v_ca <= 0) throw InputError("DEM: the gradation has no coarse aggregate above the cut sieve");
  if (v.v_fam <= 0)
    throw InputError(fmt::format("DEM: Gmm {} leaves no volume for the FAM (100/Gmm = {:.2f} cm³ < V_ca = {:.2f} cm³ per 100 g)",
                                 mix.gmm, 100.0 / mix.gmm, v.v_ca));
  v.phi_vol = v.v_ca / v.v_fam;
  v.v_fines = ps * (1.0 - v.coarse_fraction_of_aggregate) / mix.gsb;
  v.fines_fraction_of_fam = v.v_fines / v.v_fam;
  // only for a gradation the rest of the DEM accepts (validated elsewhere, named there)
  bool has_cut = false;
  for (double d : mix.gradation.size_mm) has_cut = has_cut || gradation::same_sieve(d, mix.coarse_cut_mm);
  if (has_cut && gradation::check_gradation(mix.gradation.size_mm, mix.gradation.percent_passing).empty()) {
    const auto classes = packing::classes_passing(mix.gradation, mix.coarse_cut_mm, kFinesResidualPacking, kFinesPanSizeRatio);
    if (!classes.empty()) v.fines_packing = packing::compressible_packing(classes, kFinesCompactionIndex).packing;
  }
  return v;
}

double fines_jamming_in_use(const MixVolumes& v, const GyratorySettings& st) {
  return st.fines_jamming_fraction > 0 ? st.fines_jamming_fraction
         : st.fines_packing_ratio > 0  ? st.fines_packing_ratio * v.fines_packing
                                       : 0.0;
}

double fam_air_dilation(const MixVolumes& v, const GyratorySettings& st, double air_per_fam) {
  const double a = std::max(air_per_fam, 0.0);
  const double jam = fines_jamming_in_use(v, st);
  if (!(jam > 0)) return st.air_dilation * a;
  if (!(v.fines_fraction_of_fam > 0)) return 0.0;  // no fines: nothing to jam
  // Eq 3.12's x = (φc − φ)/φ with φ = V_fines/(V_FAM + V_air), φc = φ*
  return st.air_dilation * std::max(0.0, jam * (1.0 + a) / v.fines_fraction_of_fam - 1.0);
}

CommonGyrations common_gyrations(const std::vector<int>& n_pred, const std::vector<double>& pred,
                                 const std::vector<int>& n_meas, const std::vector<double>& meas) {
  CommonGyrations c;
  for (std::size_t i = 0; i < n_meas.size(); ++i)
    for (std::size_t j = 0; j < n_pred.size(); ++j)
      if (n_pred[j] == n_meas[i] && n_meas[i] >= 1) {
        c.n.push_back(n_meas[i]);
        c.predicted.push_back(pred[j]);
        c.measured.push_back(meas[i]);
      }
  return c;
}

double curve_rmse(const std::vector<int>& n_pred, const std::vector<double>& pred, const std::vector<int>& n_meas,
                  const std::vector<double>& meas) {
  const CommonGyrations c = common_gyrations(n_pred, pred, n_meas, meas);
  if (c.n.empty()) throw InputError("no gyration of the measured curve is in the prediction");
  double s = 0;
  for (std::size_t k = 0; k < c.n.size(); ++k) s += (c.predicted[k] - c.measured[k]) * (c.predicted[k] - c.measured[k]);
  return std::sqrt(s / double(c.n.size()));
}

double maximum_size_mm(const MixDesign& mix) {
  const double top = coarse_size_classes(mix.gradation, mix.coarse_cut_mm).back().upper_mm;  // classes ascend (checked)
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = 0; i < mix.gradation.size_mm.size(); ++i)
    pts.emplace_back(mix.gradation.size_mm[i], mix.gradation.percent_passing[i]);
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  gradation::Gradation g;  // largest sieve first, as the M 323 sizes read it
  g.name = mix.gradation.name;
  for (const auto& [size, pass] : pts) {
    g.size_mm.push_back(size);
    g.percent_passing.push_back(pass);
  }
  try {
    return std::min(top, gradation::maximum_size(g));
  } catch (const InputError&) {  // no sieve retains 10 %: a single-sized material
    return top;
  }
}

namespace {
constexpr double kMaxParticles = 400000;  // the engine's intended size (about 5 kB each: 80 MB at 16 000)

// Voidless specimen volume k D³ (fill height = height_ratio × D) holding the coarse
// aggregate V_ca = φ_vol/(1 + φ_vol) of it: expected particles in a mould of D metres.
double expected_particles(const MixVolumes& vol, const GyratorySettings& st, const std::vector<SizeClass>& classes,
                          double d_m) {
  const double k_vol = pi / 4.0 * st.height_ratio;
  return k_vol * d_m * d_m * d_m * vol.phi_vol / (1.0 + vol.phi_vol) * particles_per_volume(classes);
}

// The largest mould, in multiples of d_max, within kMaxParticles for this mix.
double largest_mould_dmax(const MixVolumes& vol, const GyratorySettings& st, const std::vector<SizeClass>& classes,
                          double d_max_mm) {
  return std::cbrt(kMaxParticles / expected_particles(vol, st, classes, d_max_mm * 1e-3));
}
}  // namespace

const char* shape_name(Shape shape) { return shape == Shape::sphere ? "sphere" : "composite"; }

Shape parse_shape(const std::string& name, const std::string& what) {
  for (const Shape s : {Shape::sphere, Shape::composite})
    if (name == shape_name(s)) return s;
  throw InputError(fmt::format("{} '{}': use sphere or composite", what, name));
}

const char* lubrication_name(LubricationModel law) {
  switch (law) {
    case LubricationModel::fam: return "fam";
    case LubricationModel::newtonian: return "newtonian";
    case LubricationModel::none: break;
  }
  return "none";
}

LubricationModel parse_lubrication(const std::string& name, const std::string& what) {
  for (const auto law : {LubricationModel::fam, LubricationModel::newtonian, LubricationModel::none})
    if (name == lubrication_name(law)) return law;
  throw InputError(fmt::format("{} '{}': use fam, newtonian or none", what, name));
}

double max_dt_fraction(LubricationModel law) {
  return law == LubricationModel::fam ? kMaxDtFractionFam : kMaxDtFractionOther;
}

double effective_dt_fraction(const GyratorySettings& st) {
  return st.dt_fraction != 0 ? st.dt_fraction : max_dt_fraction(st.lubrication);
}

FamWarmStart effective_fam_warm_start(const GyratorySettings& st) {
  if (st.fam_warm_start != FamWarmStart::automatic) return st.fam_warm_start;
  return st.lubrication == LubricationModel::fam ? FamWarmStart::extrapolated : FamWarmStart::previous;
}

void validate_settings(const MixDesign& mix, const GyratorySettings& st) {
  // Every bound is also a finiteness check (NaN fails each comparison).
  auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (st.gyrations < 1 || st.gyrations > 1000) throw InputError(fmt::format("gyrations {}: need 1..1000", st.gyrations));
  // The ranges the convergence study covers (README): k halved from 400 moves the curve
  // by 0.19 %Gmm, larger k were not shown converged; E/1 … E/100 were simulated.
  if (!in(st.time_compression, 1, 400))
    throw InputError(fmt::format("time_compression {}: the factor k must be in [1, 400] (halving k = 400 moves the "
                                 "curve by 0.19 %Gmm; larger k are not shown to converge)",
                                 st.time_compression));
  if (!in(st.stiffness_reduction, 1, 100))
    throw InputError(fmt::format("stiffness_reduction {}: must be in [1, 100] (E/100 already overlaps 2 % of d and "
                                 "packs 1.7 %Gmm denser than the full modulus)",
                                 st.stiffness_reduction));
  if (!(st.viscosity_cP > 0 && st.viscosity_cP <= 1e9))
    throw InputError(fmt::format("viscosity_cP {}: must be in (0, 1e9] cP", st.viscosity_cP));
  if (!(st.fam_scale > 0 && st.fam_scale <= 1e12))
    throw InputError(fmt::format("fam_scale {}: must be in (0, 1e12]", st.fam_scale));
  if (!(st.fam_bingham_number >= 0 && st.fam_bingham_number <= 1e4))
    throw InputError(fmt::format("fam_bingham_number {}: must be in [0, 1e4]", st.fam_bingham_number));
  if (!in(st.air_dilation, 0, 100)) throw InputError(fmt::format("air_dilation {}: must be in [0, 100]", st.air_dilation));
  if (!(st.fines_jamming_fraction == 0 || in(st.fines_jamming_fraction, 0.3, 0.95)))
    throw InputError(fmt::format("fines_jamming_fraction {}: the fines' jamming solid fraction must be in [0.3, 0.95] "
                                 "(0 = the FAM's own V_fines/V_FAM)",
                                 st.fines_jamming_fraction));
  if (!(st.fines_packing_ratio == 0 || in(st.fines_packing_ratio, 0.5, 1.2)))
    throw InputError(fmt::format("fines_packing_ratio {}: the fines' jamming fraction over their CPM packing must be "
                                 "in [0.5, 1.2] (0 = off)",
                                 st.fines_packing_ratio));
  if (st.fines_packing_ratio != 0 && st.fines_jamming_fraction != 0)
    throw InputError(fmt::format("fines_packing_ratio {} and fines_jamming_fraction {}: set one of the two",
                                 st.fines_packing_ratio, st.fines_jamming_fraction));
  if (!(st.shape_ratio > 0 && st.shape_ratio <= 1))
    throw InputError(fmt::format("shape_ratio {}: the composite's R2/R1 must be in (0, 1]", st.shape_ratio));
  if (st.fam_max_iterations < 1 || st.fam_max_iterations > 1000)
    throw InputError(fmt::format("fam_max_iterations {}: need 1..1000", st.fam_max_iterations));
  if (st.dt_fraction != 0 && !(st.dt_fraction > 0 && st.dt_fraction <= max_dt_fraction(st.lubrication)))
    throw InputError(fmt::format("dt_fraction {}: the time step must be in (0, {:g}] of the Rayleigh time under the {} "
                                 "law (0 = that largest stable step)",
                                 st.dt_fraction, max_dt_fraction(st.lubrication), lubrication_name(st.lubrication)));
  if (!in(st.material.friction, 0, 2)) throw InputError(fmt::format("material.friction {}: must be in [0, 2]", st.material.friction));
  if (!in(st.material.wall_friction, 0, 2))
    throw InputError(fmt::format("material.wall_friction {}: must be in [0, 2]", st.material.wall_friction));
  if (!in(st.diameter_mm, 0, 500))
    throw InputError(fmt::format("diameter_mm {}: a mould diameter must be in (0, 500] mm (0 = from particles or mould_diameter_dmax)",
                                 st.diameter_mm));
  // Finer explicit particles are the mineral filler of the FAM, and the time step
  // shrinks with the smallest radius (t_R ∝ R).
  if (!in(mix.coarse_cut_mm, 0.075, 100))
    throw InputError(fmt::format("coarse_cut_mm {}: the cut sieve must be in [0.075, 100] mm", mix.coarse_cut_mm));
  // Moulds in multiples of d_max: at least 2 d_max (narrower, the largest particles
  // bridge the mould), at most what kMaxParticles allows for this gradation.
  const auto& ex = st.extrapolation;
  const bool dmax_mould = ex.mould_count() == 0 && uses_mould_dmax(st);
  if (dmax_mould && !(st.mould_diameter_dmax >= 2))
    throw InputError(fmt::format("mould_diameter_dmax {}: a mould must be at least 2 d_max wide (or give diameter_mm or "
                                 "particles; the report's chamber study converges from 7.07 d_max)",
                                 st.mould_diameter_dmax));
  if (!ex.particles.empty() && !ex.diameters_dmax.empty())
    throw InputError("extrapolation.diameters_dmax and extrapolation.particles: give the moulds one way");
  for (double k : ex.diameters_dmax)
    if (!(k >= 2))
      throw InputError(fmt::format("extrapolation.diameters_dmax {}: each mould must be at least 2 d_max wide", k));
  if (!ex.diameters_dmax.empty()) {
    auto ks = ex.diameters_dmax;
    std::sort(ks.begin(), ks.end());
    if (ks.size() < 2 || std::adjacent_find(ks.begin(), ks.end()) != ks.end())
      throw InputError(fmt::format("extrapolation.diameters_dmax {}: give two or more different mould sizes, e.g. 3.4,5",
                                   fmt::join(ex.diameters_dmax, ",")));
  }
  // the compactor first: the mould-size limit below uses height_ratio
  auto compactor = [&](const char* field, double v, double lo, double hi, const char* unit) {
    if (!in(v, lo, hi))
      throw InputError(fmt::format("{} {}: outside the compactor's range [{:g}, {:g}]{}", field, v, lo, hi, unit));
  };
  compactor("pressure_kPa", st.pressure_kPa, 1, 10000, " kPa");
  compactor("tilt_deg", st.tilt_deg, 0.1, 10, " degrees");
  compactor("rpm", st.rpm, 1, 1000, " gyrations per minute");
  compactor("height_ratio", st.height_ratio, 0.1, 10, " (specimen height / mould diameter)");
  if (dmax_mould || !ex.diameters_dmax.empty()) {
    const auto classes = coarse_size_classes(mix.gradation, mix.coarse_cut_mm);
    const double d_max = maximum_size_mm(mix);
    const double limit = largest_mould_dmax(mix_volumes(mix), st, classes, d_max);
    auto check = [&](const char* field, double k) {
      if (!(k <= limit) || !(k * d_max <= 500))
        throw InputError(fmt::format("{} {}: a {:.4g} mm mould (d_max {:g} mm) is beyond the engine's size limit "
                                     "({:g} particles, about 2 GB of memory, or a 500 mm mould); at most {:.3g} d_max "
                                     "for this mix",
                                     field, k, k * d_max, d_max, kMaxParticles, std::min(limit, 500 / d_max)));
    };
    if (dmax_mould) check("mould_diameter_dmax", st.mould_diameter_dmax);
    for (double k : ex.diameters_dmax) check("extrapolation.diameters_dmax", k);
  }
  if (ex.mould_count() > 0 && !(st.extrapolation.target_diameter_mm > 0 && st.extrapolation.target_diameter_mm <= 500))
    throw InputError(fmt::format("extrapolation.target_diameter_mm {}: the extrapolation's target diameter must be in (0, 500] mm",
                                 st.extrapolation.target_diameter_mm));
  if (st.fines_packing_ratio > 0 && !(mix_volumes(mix).fines_packing > 0))
    throw InputError(fmt::format("fines_packing_ratio {}: the gradation gives no fines packing (it needs a sieve at "
                                 "coarse_cut_mm {:g} mm with material passing it)",
                                 st.fines_packing_ratio, mix.coarse_cut_mm));
}

namespace {
// The specimen: mould and particle count (from the diameter, or the diameter from the
// count), the particle sizes, the FAM volume (V_FAM = V_ca/φ_vol) and coating (Eq 4.5).
struct Specimen {
  MixVolumes vol;
  std::size_t n = 0;
  double dmould = 0;
  std::vector<double> diam;
  double v_ca = 0, v_fam = 0, d_mean = 0, dmin = 0, coating = 0;
};

// The mould diameter (m) and particle count: the count from the diameter, or the
// diameter from the count (voidless volume k D³ holding V_ca = φ_vol/(1 + φ_vol) of it).
std::pair<double, std::size_t> mould_and_count(const MixVolumes& vol, const GyratorySettings& st, double d_max_mm,
                                               const std::vector<SizeClass>& classes) {
  const double npv = particles_per_volume(classes);
  double dmould = 0;
  std::size_t n = 0;
  const double k_vol = pi / 4.0 * st.height_ratio;  // voidless volume = k D³
  if (st.diameter_mm > 0 || uses_mould_dmax(st)) {
    // D × d_max is the mould itself; the count rounds the particles it holds
    dmould = st.diameter_mm > 0 ? st.diameter_mm * 1e-3 : st.mould_diameter_dmax * d_max_mm * 1e-3;
    const double count = std::round(expected_particles(vol, st, classes, dmould));
    if (!(count <= kMaxParticles))
      throw InputError(fmt::format("DEM: a {:.4g} mm mould holds about {:.3g} particles, beyond this engine's intended size "
                                   "(400 000)", dmould * 1e3, count));
    n = std::size_t(count);
  } else {
    n = st.particles;
    const double v_ca = double(n) / npv;
    dmould = std::cbrt(v_ca * (1.0 + vol.phi_vol) / vol.phi_vol / k_vol);
  }
  if (n < 20) {
    const char* field = st.diameter_mm > 0 ? "diameter_mm" : uses_mould_dmax(st) ? "mould_diameter_dmax" : "particles";
    const double value = st.diameter_mm > 0 ? st.diameter_mm : uses_mould_dmax(st) ? st.mould_diameter_dmax : double(n);
    throw InputError(fmt::format("{} {:g}: the mould holds only {} coarse particles of this mix; at least 20 are "
                                 "needed (a larger mould)", field, value, n));
  }
  if (double(n) > kMaxParticles) throw InputError(fmt::format("DEM: {} particles is beyond this engine's intended size", n));
  return {dmould, n};
}

}  // namespace

MouldSize mould_size(const MixDesign& mix, const GyratorySettings& settings) {
  const auto classes = coarse_size_classes(mix.gradation, mix.coarse_cut_mm);
  const double d_max = maximum_size_mm(mix);
  const auto [dmould, n] = mould_and_count(mix_volumes(mix), settings, d_max, classes);
  return {dmould * 1e3, n, d_max};
}

namespace {
Specimen size_specimen(const MixDesign& mix, const GyratorySettings& st, std::mt19937_64& rng, GyratoryResult& res) {
  Specimen sp;
  sp.vol = mix_volumes(mix);
  const MixVolumes& vol = sp.vol;
  const auto classes = coarse_size_classes(mix.gradation, mix.coarse_cut_mm);
  res.phi_vol = vol.phi_vol;
  const auto [dmould, n] = mould_and_count(vol, st, maximum_size_mm(mix), classes);

  sp.diam = sample_diameters(classes, n, rng);
  double v_ca = 0, dsum = 0, dmin = 1e9, dmax = 0;
  for (double d : sp.diam) {
    v_ca += pi / 6.0 * d * d * d;
    dsum += d;
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  const double v_fam = v_ca / vol.phi_vol;
  const double d_mean = dsum / double(n);
  const double coating = coating_thickness(vol.phi_vol, 0.5 * d_mean);  // Eq 4.5, R_a = mean radius
  res.particles = n;
  res.diameter_mm = dmould * 1e3;
  res.d_max_mm = dmax * 1e3;
  res.d_mean_mm = d_mean * 1e3;
  res.coating_mm = coating * 1e3;
  res.coarse_cut_mm = mix.coarse_cut_mm;
  sp.n = n;
  sp.dmould = dmould;
  sp.v_ca = v_ca;
  sp.v_fam = v_fam;
  sp.d_mean = d_mean;
  sp.dmin = dmin;
  sp.coating = coating;
  return sp;
}

// The compaction's numerics and time scales, and the quasi-static check of Eq 3.7.
struct Numerics {
  Material mat, mat_prep;
  double dt_prep = 0, dt = 0, t_gyr = 0, p_target = 0, theta = 0, eta_f = 0, shear_rate = 0;
};

Numerics set_numerics(const GyratorySettings& st, const Specimen& sp, GyratoryResult& res) {
  const double dmin = sp.dmin, d_mean = sp.d_mean;
  // Compaction numerics (stiffness reduction, step) are the user's; the specimen is
  // prepared with fixed ones (E/100, 0.2 t_R), so that a convergence study compacts
  // the same loose specimen.
  Material mat = st.material;
  mat.youngs /= st.stiffness_reduction;
  Material mat_prep = st.material;
  mat_prep.youngs /= 100.0;
  const double dt_prep = 0.2 * rayleigh_time(0.5 * dmin, mat_prep);
  res.rayleigh_time_s = rayleigh_time(0.5 * dmin, mat);
  const double dt = effective_dt_fraction(st) * res.rayleigh_time_s;
  res.dt_s = dt;
  const double t_gyr = gyration_time_s(st.rpm, st.time_compression);
  res.gyration_time_s = t_gyr;
  const double p_target = st.pressure_kPa * 1e3;
  const double theta = st.tilt_deg * pi / 180.0;
  const double eta_f = st.viscosity_cP * 1e-3 / st.time_compression;
  const double shear_rate = gyratory_shear_rate(theta, t_gyr);
  res.inertial_number = inertial_number(shear_rate, d_mean, p_target, mat.density);
  res.viscous_number = viscous_number(eta_f, shear_rate, p_target);
  const RunChecks& chk = st.checks;
  if (!(res.inertial_number <= chk.max_inertial_number))
    throw NumericalError(fmt::format(
        "DEM check failed: inertial number I = {:.3g} exceeds {:g}, the flow is not quasi-static (Eq 3.7 at the "
        "gyratory shear rate); lower time_compression (now {:g}; I grows like k)",
        res.inertial_number, chk.max_inertial_number, st.time_compression));
  return {mat, mat_prep, dt_prep, dt, t_gyr, p_target, theta, eta_f, shear_rate};
}

// Specimen preparation: the bodies placed loose in the mould, then gravity settling with
// the coating gaps (Section 4.6.2). Returns the progress estimate of the whole run (steps).
double prepare_specimen(Engine& eng, const Specimen& sp, const Numerics& nu, const GyratorySettings& st,
                        std::mt19937_64& rng, GyratoryResult& res, std::chrono::steady_clock::time_point t_start) {
  const auto& diam = sp.diam;
  const std::size_t n = sp.n;
  const double coating = sp.coating, d_mean = sp.d_mean, dt_prep = nu.dt_prep, dt = nu.dt, t_gyr = nu.t_gyr;
  // bodies
  std::vector<double> bound;
  std::vector<CompositeGeometry> geo;
  for (double d : diam) {
    if (st.shape == Shape::composite) {
      const auto g = composite_for_diameter(d, st.shape_ratio);
      geo.push_back(g);
      bound.push_back(std::max(std::fabs(g.z_main) + g.r1, std::fabs(g.z_peri) + g.r2) + coating);
    } else {
      bound.push_back(0.5 * d + coating);
    }
  }
  const double rc = 0.5 * sp.dmould;
  auto pos = place_loose(bound, rc, 0.40, rng);
  for (std::size_t i = 0; i < n; ++i) {
    if (st.shape == Shape::composite) eng.add_composite(pos[i], random_quaternion(rng), geo[i]);
    else eng.add_sphere(pos[i], 0.5 * diam[i]);
  }
  res.spheres = eng.spheres();

  Mould& mo = eng.mould();
  mo.cylinder = true;
  mo.radius = rc;
  mo.bottom = true;
  mo.top = false;
  mo.z_bottom = 0;
  eng.set_contact_offset(coating);
  double h_col = 0;
  for (const auto& p : pos) h_col = std::max(h_col, p[2]);
  // settling under 10 g (preparation only; the packing of a deposit does not depend on g
  // when contacts are this stiff), back to 1 g for compaction
  const double g0 = 98.1;
  eng.set_gravity({0, 0, -g0});
  const double t_fall = std::sqrt(2.0 * h_col / g0);
  const double v_tol = 0.02 * std::sqrt(g0 * d_mean);
  const std::size_t chunk = 250;
  const std::size_t max_settle = std::size_t(12.0 * t_fall / dt_prep) + 10 * chunk;
  const double total_est = double(max_settle) * 0.4 + double(st.gyrations + 1) * t_gyr / dt;
  std::size_t settle = 0;
  int quiet = 0;
  while (settle < max_settle) {
    eng.run(chunk);
    settle += chunk;
    eng.check_health(50.0);
    if (st.progress) st.progress(double(settle) / total_est, "settling");
    // Settled: every particle slower than v_tol; or, after 3 fall times, the RMS speed
    // below 2 v_tol — a few frictional spheres can keep rolling on the bed's surface (no
    // rolling resistance) without changing the packing, and compaction starts from rest.
    const double t_now = eng.time();
    if (t_now > t_fall && (max_speed(eng) < v_tol || (t_now > 3.0 * t_fall && rms_speed(eng) < 2.0 * v_tol))) {
      if (++quiet >= 2) break;
    } else {
      quiet = 0;
    }
  }
  if (settle >= max_settle)
    throw NumericalError(fmt::format("DEM: the specimen did not settle within {:.3g} s of simulated time", eng.time()));
  res.settle_steps = settle;
  res.settle_wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return total_est;
}

// Running sums of the compaction that the result's diagnostics need.
struct CompactionSums {
  double ov_sum = 0, ov_max = 0, cpp_sum = 0;
  std::size_t ov_cnt = 0, cpp_cnt = 0;
};

// Compaction (Section 4.6.2, AASHTO T 312): the FAM law switched on, the bottom plate
// servo-controlled to the pressure, the mould axis precessing; %Gmm (Eq 4.6) and the run
// checks at the end of every gyration.
CompactionSums compact(Engine& eng, const Specimen& sp, const Numerics& nu, const GyratorySettings& st,
                       double total_est, GyratoryResult& res) {
  const std::size_t n = sp.n;
  const MixVolumes& vol = sp.vol;
  const double v_ca = sp.v_ca, v_fam = sp.v_fam, d_mean = sp.d_mean, coating = sp.coating, rc = 0.5 * sp.dmould;
  const double dmould = sp.dmould, dt = nu.dt, t_gyr = nu.t_gyr, p_target = nu.p_target, theta = nu.theta;
  const double eta_f = nu.eta_f, shear_rate = nu.shear_rate;
  const Material& mat = nu.mat;
  const RunChecks& chk = st.checks;
  Mould& mo = eng.mould();
  // the settling's own step budget, for the progress fraction
  const double settle_share = total_est - double(st.gyrations + 1) * t_gyr / dt;
  eng.clear_velocities();
  eng.set_gravity({0, 0, -9.81});
  eng.set_material(mat);  // pair constants follow at the list rebuild below
  eng.set_time_step(dt);
  const double z_top = top_of_bed(eng);  // coated bed top
  eng.set_contact_offset(0.0);
  mo.top = true;
  mo.z_top = z_top;
  mo.v_top = 0;
  auto percent_gmm = [&](double tilt) {
    const double a0 = pi * rc * rc / std::cos(tilt);  // horizontal section of the tilted mould
    return 100.0 * (v_ca + v_fam) / (a0 * (mo.z_top - mo.z_bottom));  // Eq 4.6
  };
  res.loose_percent_gmm = percent_gmm(0.0);

  LubricationLaw law = eng.config().lubrication;
  law.model = st.lubrication;
  law.eta_f = eta_f;
  law.h_max = coating;                      // force vanishes beyond 2 t_c (Section 3.3)
  law.roughness = st.roughness_fraction * coating;
  law.fluid_volume = v_fam / (3.0 * double(n));  // ~6 bridges per particle, each shared by two
  law.scale = st.fam_scale;
  law.d_mean = d_mean;
  law.rho_s = mat.density;
  law.shear_rate = shear_rate;
  eng.set_lubrication(law);
  eng.set_lubrication_max_iterations(st.fam_max_iterations);
  eng.set_lubrication_extrapolated_start(effective_fam_warm_start(st) == FamWarmStart::extrapolated);

  double plate_mass = 0;
  for (std::size_t b = 0; b < eng.bodies(); ++b) plate_mass += eng.mass(b);
  const double area = pi * rc * rc;
  // light viscous relaxation (time ~ t_gyr/4). Its share c·v of the load grows like D²
  // (plate mass ∝ D³, plate speed ∝ D): < 1 % up to D ≈ 60 mm, 10–15 % at 150 mm, so
  // beyond 60 mm c is scaled by (60 mm / D)² to keep that share (the specimen's FAM
  // damps the plate there anyway).
  const double c_scale = std::min(1.0, (0.060 / dmould) * (0.060 / dmould));
  const double c_plate = 4.0 * plate_mass / t_gyr * c_scale;
  double v_plate = 0;
  // Pressure ramped and held without tilt; the precession then starts and is counted from
  // its first revolution, the tilt reaching 1.25° within the first half of gyration 1 — a
  // compactor's counter counts the revolutions of its gyration mechanism, and the report's
  // DEM gyrates from t = 0 (Section 4.6.2). N = 0 is the specimen under load before that.
  const double t_ramp = 0.25 * t_gyr, t_hold = 0.25 * t_gyr, t_tilt = 0.5 * t_gyr;
  const double t0 = eng.time();
  const std::size_t steps_pre = std::size_t((t_ramp + t_hold) / dt);
  const std::size_t steps_gyr = std::size_t(std::ceil(t_gyr / dt));
  double psi = 0;
  // γ̇₀ of fam_bingham_number, in this run's compressed time
  const double bingham = st.lubrication == LubricationModel::fam ? st.fam_bingham_number : 0.0;
  const double ref_rate =
      gyratory_shear_rate(kBinghamTiltDeg * pi / 180.0, gyration_time_s(kBinghamRpm, st.time_compression));
  std::size_t done = 0;
  const std::size_t total_steps = steps_pre + steps_gyr * std::size_t(st.gyrations);
  double p_sum = 0, p_sq = 0, ov_sum = 0, ov_max = 0, cpp_sum = 0;
  std::size_t cpp_cnt = 0;
  std::size_t p_cnt = 0, ov_cnt = 0;
  int gyr = 0;
  std::size_t in_gyr = 0;
  for (; done < total_steps; ++done) {
    const double t = eng.time() - t0;
    const double p_now = p_target * std::min(1.0, t / t_ramp);
    double tilt = 0;
    if (t > t_ramp + t_hold) {
      tilt = theta * std::min(1.0, (t - t_ramp - t_hold) / t_tilt);
      psi += 2.0 * pi * dt / t_gyr;
    }
    const std::array<double, 3> axis{std::sin(tilt) * std::cos(psi), std::sin(tilt) * std::sin(psi), std::cos(tilt)};
    // precession without spin: Ω = a × da/dt
    const double dpsi = (t > t_ramp + t_hold) ? 2.0 * pi / t_gyr : 0.0;
    const std::array<double, 3> adot{-std::sin(tilt) * std::sin(psi) * dpsi, std::sin(tilt) * std::cos(psi) * dpsi, 0.0};
    mo.axis = axis;
    mo.omega = {axis[1] * adot[2] - axis[2] * adot[1], axis[2] * adot[0] - axis[0] * adot[2],
                axis[0] * adot[1] - axis[1] * adot[0]};
    mo.pivot = {0.0, 0.0, 0.5 * (mo.z_bottom + mo.z_top)};
    eng.set_lubrication_pressure(std::max(p_now, 1e3));
    if (bingham > 0) {
      // Bingham FAM: η_f (1 + B γ̇₀/γ̇), γ̇ the specimen's deformation rate — the gyration's
      // shear, or the axial rate at which the ram compresses it where that is larger (as
      // before the tilt) — at least 0.1 % of γ̇₀ (GyratorySettings::fam_bingham_number)
      const double axial = std::fabs(v_plate) / (mo.z_top - mo.z_bottom);
      const double rate = std::max({gyratory_shear_rate(tilt, t_gyr), axial, 1e-3 * ref_rate});
      eng.set_lubrication_scale(st.fam_scale * (1.0 + bingham * ref_rate / rate));
    }
    // FAM air dilation from the current specimen volume (Eq 4.6 volumes)
    const double v_air = pi * rc * rc / std::cos(tilt) * (mo.z_top - mo.z_bottom) - (v_ca + v_fam);
    eng.set_air_dilation(fam_air_dilation(vol, st, v_air / v_fam));
    eng.run(1);
    // servo: plate of the specimen's mass, driven by (p A − load), viscous relaxation
    const double load = eng.loads().bottom;
    v_plate = (v_plate + dt * (p_now * area - load) / plate_mass) / (1.0 + c_plate * dt / plate_mass);
    mo.v_bottom = v_plate;
    if (done == steps_pre) res.initial_percent_gmm = percent_gmm(tilt);
    if (done >= steps_pre) {
      const double pm = load / area;
      p_sum += pm;
      p_sq += (pm - p_target) * (pm - p_target);
      ++p_cnt;
      if (done % 20 == 0) {
        const auto cs = eng.contact_stats();
        cpp_sum += 2.0 * double(cs.contacts) / double(eng.bodies());
        ++cpp_cnt;
        if (cs.contacts) {
          ov_sum += cs.mean_overlap_ratio;
          ov_max = std::max(ov_max, cs.max_overlap_ratio);
          ++ov_cnt;
        }
      }
      if (++in_gyr == steps_gyr) {
        ++gyr;
        in_gyr = 0;
        res.gyration.push_back(gyr);
        res.percent_gmm.push_back(percent_gmm(tilt));
        res.height_mm.push_back((mo.z_top - mo.z_bottom) * 1e3);
        res.pressure_kPa.push_back(p_sum / double(p_cnt) * 1e-3);
        res.pressure_rms_kPa.push_back(std::sqrt(p_sq / double(p_cnt)) * 1e-3);
        p_sum = p_sq = 0;
        p_cnt = 0;
        check_gyration(res, chk, st, ov_cnt ? ov_sum / double(ov_cnt) : 0.0, ov_max);
        if (st.snapshot) st.snapshot(make_snapshot(eng, gyr, res, eng.time() - t0));
      }
    }
    if (done % 500 == 0) {
      eng.check_health(50.0);
      if (st.progress) st.progress((settle_share + double(done)) / total_est, "compaction");
    }
  }
  return {ov_sum, ov_max, cpp_sum, ov_cnt, cpp_cnt};
}

// The run's diagnostics: costs, overlaps, contacts, FAM solver terminations.
void finish_result(const Engine& eng, const GyratorySettings& st, const CompactionSums& cs, GyratoryResult& res,
                   std::chrono::steady_clock::time_point t_start) {
  const RunChecks& chk = st.checks;
  const double ov_sum = cs.ov_sum, ov_max = cs.ov_max, cpp_sum = cs.cpp_sum;
  const std::size_t ov_cnt = cs.ov_cnt, cpp_cnt = cs.cpp_cnt;
  for (double g : res.percent_gmm)
    if (!std::isfinite(g) || g <= 0 || g > 130)
      throw NumericalError(fmt::format("DEM: implausible %Gmm {:.3g} (the run diverged)", g));
  res.mean_overlap_ratio = ov_cnt ? ov_sum / double(ov_cnt) : 0.0;
  res.max_overlap_ratio = ov_max;
  res.steps = eng.steps_done();
  res.lubrication_iterations = double(eng.lubrication_iterations()) / double(std::max<std::size_t>(1, res.steps - res.settle_steps));
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  res.rebuilds = eng.rebuilds();
  res.contacts_per_particle = cpp_cnt ? cpp_sum / double(cpp_cnt) : 0.0;
  const FamSolveStats& fs = eng.lubrication_solves();
  res.fam_solves = fs.solves;
  res.fam_iteration_limit = fs.iteration_limit;
  res.fam_breakdown = fs.breakdown;
  res.fam_solver_flagged = fs.solves > 0 && double(fs.iteration_limit + fs.breakdown) >
                                                chk.max_solver_limit_fraction * double(fs.solves);
}
}  // namespace

GyratoryResult simulate_gyratory(const MixDesign& mix, const GyratorySettings& st) {
  const auto t_start = std::chrono::steady_clock::now();
  validate_settings(mix, st);
  GyratoryResult res;
  std::mt19937_64 rng(st.seed);
  const Specimen sp = size_specimen(mix, st, rng, res);
  const Numerics nu = set_numerics(st, sp, res);
  EngineConfig cfg;
  cfg.material = nu.mat_prep;
  cfg.dt = nu.dt_prep;
  cfg.threads = st.threads;
  cfg.lubrication.model = LubricationModel::none;
  cfg.skin = 0.5 * sp.dmin;  // measured: 15 % faster than 0.15 d_min (fewer list builds), 0.9 slower again
  Engine eng(cfg);
  const double total_est = prepare_specimen(eng, sp, nu, st, rng, res, t_start);
  const CompactionSums sums = compact(eng, sp, nu, st, total_est, res);
  eng.check_health(50.0);
  finish_result(eng, st, sums, res, t_start);
  return res;
}

GyratorySettings full_size_settings(GyratorySettings base) {
  base.extrapolation.particles = {300, 2000};
  base.extrapolation.diameters_dmax.clear();
  base.extrapolation.target_diameter_mm = 150;
  base.diameter_mm = 0;
  base.mould_diameter_dmax = 0;
  // `mixtool dem calibrate … --full-size --replicates 2 --initial-step 0.3
  // --max-evaluations 10` on Cat 3 N50 (from the first calibration, 3.758e6 and 0.3111):
  // RMSE 0.35 %Gmm, 0.71 on a repeat — two seeds of an extrapolated curve (README)
  base.fam_scale = 3.422e6;
  base.material.friction = 0.4569;
  base.stiffness_reduction = 100;  // the numerics that calibration was made with
  // E/100 composites overlap 1.8 % of d on average at 300 particles (Cat 3 N50, measured:
  // the default 1.5 % limit stops this route at gyration 1). The calibration above was made
  // with those overlaps, so the route keeps them, with the limit stated (mixtool prints it);
  // a full-size calibration at E/5 would restore the default limit.
  base.checks.max_mean_overlap = 0.025;
  return base;
}

GyratoryResult extrapolate_in_diameter(const std::vector<GyratoryResult>& runs, double target_diameter_mm) {
  if (runs.size() < 2) throw InputError("mould extrapolation needs specimens in at least two moulds");
  if (!(target_diameter_mm > 0)) throw InputError("mould extrapolation: the target diameter must be positive");
  const GyratoryResult* large = &runs.front();
  double xbar = 0;
  for (const auto& r : runs) {
    if (r.gyration != runs.front().gyration) throw InputError("mould extrapolation: the specimens have different gyrations");
    if (!(r.diameter_mm > 0)) throw InputError("mould extrapolation: a specimen has no mould diameter");
    if (r.diameter_mm > large->diameter_mm) large = &r;
    xbar += 1.0 / r.diameter_mm / double(runs.size());
  }
  double sxx = 0;
  for (const auto& r : runs) sxx += (1.0 / r.diameter_mm - xbar) * (1.0 / r.diameter_mm - xbar);
  if (!(sxx > 0)) throw InputError("mould extrapolation: the moulds must differ in diameter");
  const double x_target = 1.0 / target_diameter_mm;
  // least squares of y on x = 1/D, evaluated at x_target: φ(D) = φ∞ − c/D (Fig 3.4)
  auto at_target = [&](auto value) {
    double ybar = 0, sxy = 0;
    for (const auto& r : runs) ybar += value(r) / double(runs.size());
    for (const auto& r : runs) sxy += (1.0 / r.diameter_mm - xbar) * (value(r) - ybar);
    return ybar + sxy / sxx * (x_target - xbar);
  };
  GyratoryResult o = *large;  // diagnostics of the largest mould, costs summed below
  o.diameter_mm = target_diameter_mm;
  o.particles = std::size_t(std::llround(double(large->particles) * std::pow(target_diameter_mm / large->diameter_mm, 3)));
  o.spheres = 0;
  o.loose_percent_gmm = at_target([](const GyratoryResult& r) { return r.loose_percent_gmm; });
  o.initial_percent_gmm = at_target([](const GyratoryResult& r) { return r.initial_percent_gmm; });
  o.steps = o.settle_steps = 0;
  o.wall_seconds = o.settle_wall_seconds = 0;
  o.mean_overlap_ratio = o.max_overlap_ratio = 0;
  for (const auto& r : runs) {
    o.steps += r.steps;
    o.settle_steps += r.settle_steps;
    o.wall_seconds += r.wall_seconds;
    o.settle_wall_seconds += r.settle_wall_seconds;
    o.mean_overlap_ratio += r.mean_overlap_ratio / double(runs.size());
    o.max_overlap_ratio = std::max(o.max_overlap_ratio, r.max_overlap_ratio);
  }
  for (std::size_t i = 0; i < o.gyration.size(); ++i) {
    o.percent_gmm[i] = at_target([i](const GyratoryResult& r) { return r.percent_gmm[i]; });
    // the voidless height is a fixed fraction of D, so h ∝ D/φ
    o.height_mm[i] = large->height_mm[i] * (target_diameter_mm / large->diameter_mm) * (large->percent_gmm[i] / o.percent_gmm[i]);
    double p = 0, prms = 0;
    for (const auto& r : runs) {
      p += r.pressure_kPa[i] / double(runs.size());
      prms = std::max(prms, r.pressure_rms_kPa[i]);
    }
    o.pressure_kPa[i] = p;
    o.pressure_rms_kPa[i] = prms;
  }
  return o;
}

void summarise_replicates(ReplicateSummary& s) {
  if (s.runs.empty()) throw InputError("no replicate specimens");
  const auto& first = s.runs.front();
  s.gyration = first.gyration;
  s.mean.clear();
  s.stdev.clear();
  s.min.clear();
  s.max.clear();
  const double n = double(s.runs.size());
  for (std::size_t i = 0; i < first.gyration.size(); ++i) {
    double sum = 0, sq = 0, lo = 1e300, hi = -1e300;
    for (const auto& run : s.runs) {
      sum += run.percent_gmm[i];
      lo = std::min(lo, run.percent_gmm[i]);
      hi = std::max(hi, run.percent_gmm[i]);
    }
    const double mean = sum / n;
    for (const auto& run : s.runs) sq += (run.percent_gmm[i] - mean) * (run.percent_gmm[i] - mean);
    s.mean.push_back(mean);
    s.stdev.push_back(s.runs.size() > 1 ? std::sqrt(sq / (n - 1)) : 0.0);
    s.min.push_back(lo);
    s.max.push_back(hi);
  }
}

ReplicateSummary simulate_replicates(const MixDesign& mix, const GyratorySettings& settings, int replicates) {
  if (replicates < 1) throw InputError(fmt::format("replicates {}: must be at least 1", replicates));
  const auto& exs = settings.extrapolation;
  const std::size_t nmould = exs.mould_count();
  if (nmould == 1) throw InputError("mould extrapolation needs at least two mould sizes");
  // The specimens: replicate-major, each mould of an extrapolation one specimen.
  const std::size_t per = std::max<std::size_t>(1, nmould);
  const std::size_t n = std::size_t(replicates) * per;
  std::vector<GyratorySettings> spec(n, settings);
  std::vector<double> weight(n, 1.0);  // progress weight ~ particle count
  for (std::size_t i = 0; i < n; ++i) {
    GyratorySettings& st = spec[i];
    st.seed = settings.seed + std::uint64_t(i / per);
    if (nmould > 0) {
      st.diameter_mm = 0;
      st.mould_diameter_dmax = 0;
      st.particles = exs.particles.empty() ? 0 : exs.particles[i % per];
      if (exs.particles.empty()) st.mould_diameter_dmax = exs.diameters_dmax[i % per];
    }
  }
  // Threads (docs/dem/model.md, Threads): specimens in parallel, one thread each, one
  // worker per specimen at most. Spare threads (fewer specimens than threads) go within
  // the specimens only from kThreadedParticles particles on, where a second thread with
  // passive waits pays: 2 threads against 1 on a quiet machine were 1.10x faster at 2000
  // composites, 1.46x at 4000 and 1.89x at 12 000; beside one CPU-bound process 13 %, 3.5 %
  // and 7 % slower. Results do not depend on the thread count (engine.hpp), so the plan
  // changes only the wall time.
  constexpr std::size_t kThreadedParticles = 4000;
  const int threads = std::max(1, settings.threads);
  const int workers = int(std::min<std::size_t>(std::size_t(threads), n));
  validate_settings(mix, settings);
  const MixVolumes volumes = mix_volumes(mix);
  const auto classes = coarse_size_classes(mix.gradation, mix.coarse_cut_mm);
  const double d_max = maximum_size_mm(mix);
  auto inner_threads = [&](const GyratorySettings& st) {
    if (workers >= threads) return 1;
    return mould_and_count(volumes, st, d_max, classes).second >= kThreadedParticles ? threads / workers : 1;
  };
  if (nmould > 0)
    for (std::size_t i = 0; i < n; ++i) weight[i] = double(mould_and_count(volumes, spec[i], d_max, classes).second);
  std::mutex mu;  // serialises the callbacks
  std::vector<double> frac(n, 0.0);
  double wsum = 0;
  for (double w : weight) wsum += w;
  for (std::size_t i = 0; i < n; ++i) {
    GyratorySettings& st = spec[i];
    st.threads = inner_threads(st);
    if (settings.progress) {
      const std::string suffix = nmould == 0                ? std::string()
                                 : exs.particles.empty() ? fmt::format(" ({:g} d_max)", st.mould_diameter_dmax)
                                                         : fmt::format(" ({} particles)", st.particles);
      st.progress = [&, i, suffix](double f, const std::string& phase) {
        std::lock_guard<std::mutex> lock(mu);
        frac[i] = std::min(f, 1.0) * weight[i];
        double done = 0;
        for (double v : frac) done += v;
        settings.progress(done / wsum, phase + suffix);
      };
    }
    if (settings.snapshot)  // numbered by specimen
      st.snapshot = [&, i](const GyrationSnapshot& snap) {
        std::lock_guard<std::mutex> lock(mu);
        GyrationSnapshot c = snap;
        c.specimen = int(i) + 1;
        settings.snapshot(c);
      };
  }
  // Largest specimens first (longest processing time first): with an extrapolation the
  // large moulds take 3-5 times as long as the small ones, and started last they would
  // leave a worker idle at the end. Each specimen is independent, so the order changes
  // only the wall time.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weight[a] > weight[b]; });
  std::vector<GyratoryResult> out(n);
  std::vector<std::exception_ptr> err(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  // a specimen's error names the specimen (its seed and mould), keeping the error's kind
  auto labelled = [&](std::size_t i, const Error& e) -> std::exception_ptr {
    std::string where;
    try {  // the mould may be what failed
      const auto [dm, count] = mould_and_count(volumes, spec[i], d_max, classes);
      where = fmt::format(" ({:.1f} mm mould, {:.2f} d_max, {} particles)", dm * 1e3, dm * 1e3 / d_max, count);
    } catch (const std::exception&) {
    }
    return with_message(e, fmt::format("specimen of seed {}{}: {}", spec[i].seed, where, e.what()));
  };
  auto work = [&] {
    for (std::size_t k; !failed && (k = next++) < n;) {
      const std::size_t i = order[k];
      try {
        out[i] = simulate_gyratory(mix, spec[i]);
      } catch (const Error& e) {
        err[i] = labelled(i, e);
        failed = true;
      } catch (...) {
        err[i] = std::current_exception();
        failed = true;
      }
    }
  };
  if (workers == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < workers; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  for (const auto& e : err)  // the first specimen's error, whatever the thread timing
    if (e) std::rethrow_exception(e);
  ReplicateSummary s;
  for (int r = 0; r < replicates; ++r) {
    if (nmould == 0) {
      s.runs.push_back(std::move(out[std::size_t(r)]));
      continue;
    }
    const std::vector<GyratoryResult> moulds(out.begin() + long(std::size_t(r) * per),
                                             out.begin() + long(std::size_t(r + 1) * per));
    s.runs.push_back(extrapolate_in_diameter(moulds, settings.extrapolation.target_diameter_mm));
    s.mould_runs.insert(s.mould_runs.end(), moulds.begin(), moulds.end());
  }
  summarise_replicates(s);
  return s;
}

CalibrationResult calibrate(const MixDesign& mix, const GyratorySettings& start, const std::vector<int>& n_meas,
                            const std::vector<double>& meas, const CalibrationSettings& cs) {
  // Parameters in unconstrained coordinates: log(fam_scale), log(μ), logit(R2/R1).
  std::vector<int> which;
  if (cs.fit_fam_scale) which.push_back(0);
  if (cs.fit_friction) which.push_back(1);
  if (cs.fit_shape_ratio) which.push_back(2);
  if (which.empty()) throw InputError("calibrate: choose at least one parameter to fit");
  if (!(cs.initial_step > 0.0 && cs.initial_step <= 3.0))
    throw InputError(fmt::format("initial_step {}: the starting simplex step must be in (0, 3] (log/logit units)", cs.initial_step));
  const int simplex_size = int(which.size()) + 1;
  if (cs.max_evaluations < simplex_size || cs.max_evaluations > 10000)
    throw InputError(fmt::format("max_evaluations {}: need {}..10000 (the starting simplex of {} parameter(s) takes {})",
                                 cs.max_evaluations, simplex_size, which.size(), simplex_size));
  if (!(cs.replicates >= 1)) throw InputError(fmt::format("replicates {}: must be at least 1", cs.replicates));
  validate_settings(mix, start);
  // The search runs in log(μ): a frictionless start could never move.
  if (cs.fit_friction && !(start.material.friction > 0)) throw InputError("calibrate: fitting friction needs a starting material.friction > 0");
  auto to_settings = [&](const std::vector<double>& x) {
    GyratorySettings s = start;
    for (std::size_t i = 0; i < which.size(); ++i) {
      if (which[i] == 0) s.fam_scale = std::exp(x[i]);
      if (which[i] == 1) s.material.friction = std::clamp(std::exp(x[i]), 0.005, 1.0);
      if (which[i] == 2) s.shape_ratio = std::clamp(1.0 / (1.0 + std::exp(-x[i])), 0.05, 1.0);
    }
    return s;
  };
  CalibrationResult out;
  double best = 1e300;
  auto objective = [&](const std::vector<double>& x) {
    const auto s = to_settings(x);
    double rmse = 1e3;
    ReplicateSummary rs;
    try {
      rs = cs.simulate ? cs.simulate(s) : simulate_replicates(mix, s, cs.replicates);
      rmse = curve_rmse(rs.gyration, rs.mean, n_meas, meas);
    } catch (const NumericalError&) {
      rmse = 1e3;  // a diverged specimen is a bad point, not a crash
    }
    ++out.evaluations;
    std::vector<double> row{s.fam_scale, s.material.friction, s.shape_ratio, rmse};
    out.history.push_back(row);
    if (cs.on_evaluation) cs.on_evaluation(out.evaluations, rmse, row);
    if (rmse < best) {
      best = rmse;
      out.fam_scale = s.fam_scale;
      out.friction = s.material.friction;
      out.shape_ratio = s.shape_ratio;
      out.rmse = rmse;
      out.best = rs;
    }
    return rmse;
  };
  std::vector<double> x0;
  for (int w : which) {
    if (w == 0) x0.push_back(std::log(start.fam_scale));
    if (w == 1) x0.push_back(std::log(start.material.friction));
    if (w == 2) x0.push_back(std::log(start.shape_ratio / (1.0 - std::min(start.shape_ratio, 0.999))));
  }
  fit::SimplexOptions so;
  so.max_evaluations = cs.max_evaluations;
  so.initial_step = cs.initial_step;
  fit::nelder_mead(objective, x0, so);  // the best point is kept by the objective, with its curves
  return out;
}

}  // namespace mix::dem
