// mixtool dem: the embedded DEM engine — predict the gyratory compaction curve of a
// candidate gradation (report Chapters 3–4) and calibrate its parameters on one curve.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <array>
#include <cctype>
#include <string_view>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "cli_common.hpp"
#include "mix/compaction.hpp"
#include "mix/dem/gyratory.hpp"
#include "mix/dem/tasks.hpp"
#include "mix/gradation.hpp"
#include "mix/error.hpp"
#include "mix/io/compaction_table.hpp"
#include "mix/io/gradation_table.hpp"
#include "mix/io/output.hpp"
#include "task_mpi.hpp"

namespace mixtool {
namespace {

using mix::io::Cell;
namespace dem = mix::dem;

const dem::GyratorySettings kDefaults{};  // the library's calibrated defaults, shown by --help

// Runs a library call with its errors restated in flags (same type, same exit code).
template <class F>
void in_cli_terms(F&& body) {
  try {
    body();
  } catch (const mix::InputError& e) {
    throw mix::InputError(with_flags(e.what(), FlagTerms::settings));
  } catch (const mix::NumericalError& e) {
    throw mix::NumericalError(with_flags(e.what(), FlagTerms::settings));
  }
}

struct DemOptions {
  InputOptions in;
  OutputOptions out;
  std::string gradation, blend;
  double pb = 0, gsb = 0, gb = 0, gmm = 0, cut_mm = 2.36;
  int gyrations = 100;
  std::size_t particles = kDefaults.particles;  // 0 = the mould of mould_dmax
  double diameter_mm = 0;
  double mould_dmax = kDefaults.mould_diameter_dmax;  // mould diameter in multiples of d_max (the calibration's)
  std::string extrapolate_dmax;                       // the moulds of a 1/D extrapolation in multiples of d_max
  std::string shape = dem::shape_name(kDefaults.shape);
  double shape_ratio = kDefaults.shape_ratio;
  double viscosity_cp = kDefaults.viscosity_cP;
  std::string lubrication = dem::lubrication_name(kDefaults.lubrication);
  double air_dilation = kDefaults.air_dilation;
  double fines_jamming = kDefaults.fines_jamming_fraction;
  double fines_packing_ratio = kDefaults.fines_packing_ratio;
  double fam_scale = kDefaults.fam_scale, friction = kDefaults.material.friction;
  double wall_friction = kDefaults.material.wall_friction, restitution = kDefaults.material.restitution;
  double time_compression = kDefaults.time_compression, stiffness_reduction = kDefaults.stiffness_reduction;
  double dt_fraction = kDefaults.dt_fraction;
  double angle_deg = kDefaults.tilt_deg, rpm = kDefaults.rpm;
  double fam_bingham = kDefaults.fam_bingham_number;
  std::uint64_t seed = 1;
  int replicates = 3;
  int threads = 2;
  std::string extrapolate_from;  // particle counts of the moulds of a 1/D extrapolation
  bool full_size = false;        // the 150 mm route with its own calibration
  std::string vtk;
  // tasks (one replicate each): --jobs, --state, --resume; mpirun/srun
  int jobs = 0;
  std::string state;
  bool resume = false;
  std::string measured, measured_model, curve;
  // calibrate
  std::string fit = "fam_scale,friction";
  int max_evaluations = 12;
  double initial_step = 0.5;
};

// The gradation reader of `mixtool gradation` (mix::io::gradations_from_table),
// grouped by the 'blend' column when there is one (else as `gradation` groups, by
// stockpile, mix, name, ...); the DEM takes one gradation, chosen by --blend.
mix::gradation::Gradation load_gradation(const DemOptions& o) {
  const auto t = load_table(o.gradation, o.in);
  const bool has_blend = t.find("blend").has_value();
  const auto set = mix::io::gradations_from_table(t, has_blend ? "blend" : "");
  if (!has_blend && !o.blend.empty() && set.gradations.size() == 1)
    throw mix::InputError(fmt::format("{}: --blend given but the file has no 'blend' column", t.source));
  std::vector<std::string> names;
  for (const auto& g : set.gradations) names.push_back(g.name);
  std::string pick = o.blend;
  if (pick.empty()) {
    if (names.size() > 1)
      throw mix::InputError(fmt::format("{}: several {} ({}); choose one with --blend", t.source,
                                        has_blend ? "blends" : "gradations", fmt::join(names, ", ")));
    pick = names.front();
  }
  const auto it = std::find(names.begin(), names.end(), pick);
  if (it == names.end())
    throw mix::InputError(fmt::format("{}: no blend '{}' (have {})", t.source, pick, fmt::join(names, ", ")));
  return set.gradations[static_cast<std::size_t>(it - names.begin())];
}

struct Measured {
  std::vector<int> n;
  std::vector<double> percent_gmm;
  std::string label;
};

// gyration,percent_gmm[,specimen] (specimens averaged per gyration), or Eq 4.4 parameters
// (curve,phi_0,b,tau_0) with --curve NAME evaluated at N = 1..gyrations.
Measured load_measured(const DemOptions& o, int gyrations) {
  Measured m;
  if (!o.measured.empty()) {
    const auto t = load_table(o.measured, o.in);
    const auto curve = mix::io::measured_curve(t);
    m.n = curve.gyration;
    m.percent_gmm = curve.percent_gmm;
    m.label = t.source;
  } else if (!o.measured_model.empty()) {
    const auto t = load_table(o.measured_model, o.in);
    const auto& name = t.column("curve");
    const auto& phi0 = mix::io::numeric_column(t, "phi_0");
    const auto& b = mix::io::numeric_column(t, "b");
    const auto& tau = mix::io::numeric_column(t, "tau_0");
    std::vector<std::string> names;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      names.push_back(name.text(r));
      if (name.text(r) != o.curve) continue;
      // Eq 4.4: phi_0 a volume fraction, b and tau_0 positive
      if (!(phi0.value(r) > 0 && phi0.value(r) < 1))
        throw mix::InputError(fmt::format("{}: phi_0 {} is not a volume fraction in (0, 1)", t.where(r, phi0.index), phi0.value(r)));
      if (!(b.value(r) > 0 && b.value(r) < 1e6))
        throw mix::InputError(fmt::format("{}: b {} must be positive", t.where(r, b.index), b.value(r)));
      if (!(tau.value(r) > 0 && tau.value(r) < 1e9))
        throw mix::InputError(fmt::format("{}: tau_0 {} must be positive", t.where(r, tau.index), tau.value(r)));
      for (int n = 1; n <= gyrations; ++n) {
        m.n.push_back(n);
        m.percent_gmm.push_back(mix::compaction::eq44_percent_gmm(n, phi0.value(r), b.value(r), tau.value(r)));
      }
      m.label = fmt::format("{} {} (Eq 4.4)", t.source, o.curve);
    }
    if (m.n.empty())
      throw mix::InputError(fmt::format("{}: no curve '{}' (use --curve with one of: {})", t.source, o.curve, fmt::join(names, ", ")));
  }
  return m;
}

dem::GyratorySettings settings_from(const DemOptions& o) {
  dem::GyratorySettings s;
  s.gyrations = o.gyrations;
  s.particles = o.particles;
  s.diameter_mm = o.diameter_mm;
  s.mould_diameter_dmax = o.mould_dmax;
  s.shape = dem::parse_shape(o.shape, "--shape");
  s.lubrication = dem::parse_lubrication(o.lubrication, "--lubrication");
  s.shape_ratio = o.shape_ratio;
  s.viscosity_cP = o.viscosity_cp;
  s.fam_scale = o.fam_scale;
  s.air_dilation = o.air_dilation;
  s.fines_jamming_fraction = o.fines_jamming;
  s.fines_packing_ratio = o.fines_packing_ratio;
  s.material.friction = o.friction;
  s.material.wall_friction = o.wall_friction;
  s.tilt_deg = o.angle_deg;
  s.rpm = o.rpm;
  s.fam_bingham_number = o.fam_bingham;
  s.material.restitution = o.restitution;
  s.time_compression = o.time_compression;
  s.stiffness_reduction = o.stiffness_reduction;
  s.dt_fraction = o.dt_fraction;
  s.seed = o.seed;
  if (o.full_size) s.checks = dem::full_size_settings().checks;  // the E/100 route's overlap limit
  if (o.threads < 1 || o.threads > 64) throw mix::InputError("--threads must be 1..64");
  s.threads = o.threads;
  if (!o.extrapolate_from.empty() && o.extrapolate_from != "none") {
    for (const auto& item : split_list(o.extrapolate_from)) {
      std::size_t used = 0;
      long v = 0;
      try {
        v = std::stol(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != item.size() || v < 20 || v > 400000)
        throw mix::InputError(fmt::format("--extrapolate-from '{}': particle counts 20..400000, e.g. 300,1000", item));
      s.extrapolation.particles.push_back(std::size_t(v));
    }
    auto& ps = s.extrapolation.particles;
    std::sort(ps.begin(), ps.end());
    if (ps.size() < 2 || std::adjacent_find(ps.begin(), ps.end()) != ps.end())
      throw mix::InputError("--extrapolate-from: give two or more different particle counts, e.g. 300,1000");
    s.extrapolation.target_diameter_mm = o.diameter_mm != 0 ? o.diameter_mm : 150.0;  // NaN and negatives are validated
    s.diameter_mm = 0;
  }
  if (!o.extrapolate_dmax.empty() && o.extrapolate_dmax != "none") {  // ranges: validate_settings
    for (const auto& item : split_list(o.extrapolate_dmax)) {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != item.size()) throw mix::InputError(fmt::format("--extrapolate-dmax '{}': give mould diameters in d_max, e.g. 3.4,5", item));
      s.extrapolation.diameters_dmax.push_back(v);
    }
    std::sort(s.extrapolation.diameters_dmax.begin(), s.extrapolation.diameters_dmax.end());
    s.extrapolation.target_diameter_mm = o.diameter_mm != 0 ? o.diameter_mm : 150.0;
    s.diameter_mm = 0;
  }
  return s;
}

dem::MixDesign mix_from(const DemOptions& o) {
  dem::MixDesign mix;
  mix.gradation = load_gradation(o);
  mix.pb_pct = o.pb;
  mix.gsb = o.gsb;
  mix.gb = o.gb;
  mix.gmm = o.gmm;
  mix.coarse_cut_mm = o.cut_mm;
  dem::mix_volumes(mix);  // validates
  return mix;
}

// Progress with ETA on stderr (terminals only).
std::function<void(double, const std::string&)> progress_printer() {
  if (!stderr_is_tty()) return {};
  auto t0 = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [t0](double f, const std::string& phase) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - *t0).count();
    const double eta = f > 0.01 ? el * (1 - f) / f : 0;
    std::cerr << fmt::format("\rmixtool dem: {:5.1f} % ({}), {:.0f} s elapsed, ETA {:.0f} s   ", 100 * std::min(f, 1.0), phase, el, eta)
              << std::flush;
  };
}

// ParaView output (`--vtk DIR`): per specimen and gyration one VTP (PolyData) file of the
// sphere centres and one of the mould, and per specimen a .pvd time series over them.
// VTK XML, ascii; the PolyData format of https://vtk.org/Wiki/VTK_XML_Formats.
std::string field_data(const dem::GyrationSnapshot& e) {
  std::string o = "<FieldData>\n";
  auto scalar = [&](const char* name, double v) {
    o += fmt::format("<DataArray type=\"Float64\" Name=\"{}\" NumberOfTuples=\"1\" format=\"ascii\">{:.9g}</DataArray>\n", name, v);
  };
  scalar("TIME", e.gyration);
  scalar("plate_pressure_kPa", e.plate_pressure_kPa);
  scalar("percent_gmm", e.percent_gmm);
  scalar("height_mm", e.height_mm);
  scalar("simulated_time_s", e.time_s);
  return o + "</FieldData>\n";
}

// Particles: sphere centres with radius (m), particle id, velocity (m/s), the particle's
// contact count and its smallest FAM gap (m; 1 where no neighbour is within the FAM range).
void write_vtp(const std::filesystem::path& path, const dem::GyrationSnapshot& e) {
  const std::size_t n = e.position.size();
  std::string f = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  f += field_data(e);
  f += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\">\n<Points>\n", n, n);
  f += "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : e.position) f += fmt::format("{:.6e} {:.6e} {:.6e}\n", p[0], p[1], p[2]);
  f += "</DataArray>\n</Points>\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  f += "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (double r : e.radius) f += fmt::format("{:.6e}\n", r);
  f += "</DataArray>\n<DataArray type=\"Int64\" Name=\"particle\" format=\"ascii\">\n";
  for (std::size_t id : e.particle) f += fmt::format("{}\n", id);
  f += "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& v : e.velocity) f += fmt::format("{:.6e} {:.6e} {:.6e}\n", v[0], v[1], v[2]);
  f += "</DataArray>\n<DataArray type=\"Int64\" Name=\"contacts\" format=\"ascii\">\n";
  for (std::size_t c : e.contacts) f += fmt::format("{}\n", c);
  f += "</DataArray>\n<DataArray type=\"Float64\" Name=\"fam_gap\" format=\"ascii\">\n";
  for (double g : e.fam_gap_m) f += fmt::format("{:.6e}\n", std::isfinite(g) ? g : 1.0);
  f += "</DataArray>\n</PointData>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t s = 0; s < n; ++s) f += fmt::format("{}\n", s);
  f += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t s = 0; s < n; ++s) f += fmt::format("{}\n", s + 1);
  f += "</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  mix::io::write_file(path, f);
}

// The mould: the cylinder surface about its (tilted) axis between the two plates, and
// the plates as discs, 48 segments.
void write_mould_vtp(const std::filesystem::path& path, const dem::GyrationSnapshot& e) {
  constexpr int kSeg = 48;
  const auto& a = e.axis;
  // two unit vectors normal to the axis
  std::array<double, 3> u{a[2], 0.0, -a[0]};
  double un = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (un < 1e-12) u = {1, 0, 0}, un = 1;
  for (double& c : u) c /= un;
  const std::array<double, 3> v{a[1] * u[2] - a[2] * u[1], a[2] * u[0] - a[0] * u[2], a[0] * u[1] - a[1] * u[0]};
  std::vector<std::array<double, 3>> pts;
  for (double z : {e.z_bottom_m, e.z_top_m}) {
    const double t = (z - e.pivot[2]) / a[2];  // where the axis crosses the plate
    for (int k = 0; k < kSeg; ++k) {
      const double th = 2.0 * 3.14159265358979323846 * k / kSeg, c = std::cos(th), sn = std::sin(th);
      std::array<double, 3> p;
      for (int d = 0; d < 3; ++d) p[std::size_t(d)] = e.pivot[std::size_t(d)] + t * a[std::size_t(d)] + e.mould_radius_m * (c * u[std::size_t(d)] + sn * v[std::size_t(d)]);
      pts.push_back(p);
    }
  }
  std::string f = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  f += field_data(e);
  f += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfPolys=\"{}\">\n<Points>\n", pts.size(), kSeg + 2);
  f += "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : pts) f += fmt::format("{:.6e} {:.6e} {:.6e}\n", p[0], p[1], p[2]);
  f += "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int k = 0; k < kSeg; ++k) {
    const int k1 = (k + 1) % kSeg;
    f += fmt::format("{} {} {} {}\n", k, k1, kSeg + k1, kSeg + k);
  }
  for (int disc = 0; disc < 2; ++disc) {
    for (int k = 0; k < kSeg; ++k) f += fmt::format("{} ", disc * kSeg + k);
    f += "\n";
  }
  f += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (int k = 1; k <= kSeg; ++k) f += fmt::format("{}\n", 4 * k);
  f += fmt::format("{}\n{}\n", 4 * kSeg + kSeg, 4 * kSeg + 2 * kSeg);
  f += "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  mix::io::write_file(path, f);
}

// specimen{S}.pvd: the time series (timestep = gyration) of the particles (part 0) and the
// mould (part 1), for File > Open in ParaView.
void write_pvd(const std::filesystem::path& path, const std::vector<std::pair<int, std::array<std::string, 2>>>& steps) {
  std::string f = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& [gyr, files] : steps)
    for (int part = 0; part < 2; ++part)
      f += fmt::format("<DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>\n", gyr, part, files[std::size_t(part)]);
  f += "</Collection>\n</VTKFile>\n";
  mix::io::write_file(path, f);
}

// d_max: the gradation's maximum size (mix::dem::maximum_size_mm), the unit of --mould-dmax
std::string specimen_line(const dem::GyratoryResult& r, const dem::GyratorySettings& s, double d_max) {
  return fmt::format(
      "{} {} particles ({} spheres) retained on {} mm, mould D = {:.1f} mm ({:.2f} d_max, d_max = {:g} mm the "
      "gradation's maximum size; largest particle {:.2f} mm), mean d = {:.2f} mm, FAM coating t_c = {:.3f} mm (Eq 4.5, "
      "V_ca/V_FAM = {:.3f})",
      r.particles, s.shape == dem::Shape::composite ? "composite" : "spherical", r.spheres, r.coarse_cut_mm, r.diameter_mm,
      r.diameter_mm / d_max, d_max, r.d_max_mm, r.d_mean_mm, r.coating_mm, r.phi_vol);
}

// r: a simulated specimen (with extrapolation, the largest mould of the first replicate)
void add_diagnostics(mix::io::Document& doc, const dem::GyratoryResult& r, const dem::GyratorySettings& s) {
  if (s.checks.max_mean_overlap != dem::RunChecks{}.max_mean_overlap)
    doc.preamble.push_back(fmt::format("run checks: mean overlap limit {:g} % of d (default {:g} %; the full-size "
                                       "calibration was made at E/{:g})",
                                       100 * s.checks.max_mean_overlap, 100 * dem::RunChecks{}.max_mean_overlap,
                                       dem::full_size_settings().stiffness_reduction));
  doc.preamble.push_back(fmt::format(
      "numerics: dt = {:.3g} s = {} t_R (t_R = {:.3g} s, E/{:g}), time compression k = {:g} (one gyration = {:.3g} s), "
      "{} steps ({} settling); FAM scale {:.4g}, friction {:.4g}",
      r.dt_s, dem::effective_dt_fraction(s), r.rayleigh_time_s, s.stiffness_reduction, s.time_compression,
      r.gyration_time_s, r.steps, r.settle_steps, s.fam_scale, s.material.friction));
  if (s.tilt_deg != kDefaults.tilt_deg || s.rpm != kDefaults.rpm || s.fam_bingham_number != 0)
    doc.preamble.push_back(fmt::format("compactor: angle {:g} degrees, {:g} rpm; FAM Bingham number {:g}{}", s.tilt_deg,
                                       s.rpm, s.fam_bingham_number,
                                       s.fam_bingham_number != 0 ? " (a FAM with a yield stress; docs/dem/model.md)" : ""));
  doc.preamble.push_back(fmt::format(
      "quasi-static check: inertial number I = {:.2e}, viscous number Iv = {:.2e}, mean overlap = {:.2f} % of d "
      "(max {:.1f} %), {:.1f} CG iterations/step",
      r.inertial_number, r.viscous_number, 100 * r.mean_overlap_ratio, 100 * r.max_overlap_ratio, r.lubrication_iterations));
}

void run_predict(const DemOptions& o) {
  const auto mix = mix_from(o);
  auto s = settings_from(o);
  dem::validate_settings(mix, s);
  const Measured meas = load_measured(o, o.gyrations);
  s.progress = progress_printer();
  std::map<int, std::vector<std::pair<int, std::array<std::string, 2>>>> series;  // specimen → (gyration, files)
  if (!o.vtk.empty()) {
    std::filesystem::create_directories(o.vtk);
    s.snapshot = [&](const dem::GyrationSnapshot& e) {
      const std::array<std::string, 2> files{fmt::format("specimen{}_N{:03d}.vtp", e.specimen, e.gyration),
                                             fmt::format("specimen{}_mould_N{:03d}.vtp", e.specimen, e.gyration)};
      write_vtp(std::filesystem::path(o.vtk) / files[0], e);
      write_mould_vtp(std::filesystem::path(o.vtk) / files[1], e);
      series[e.specimen].push_back({e.gyration, files});
    };
  }
  // the replicates as tasks (mix::dem::predict_replicates): serially, --jobs at once, or
  // handed out by rank 0 under mpirun/srun; --state/--resume keep finished replicates
  if (o.resume && o.state.empty()) throw mix::InputError("--resume needs --state FILE");
  if (o.jobs < 0) throw mix::InputError(fmt::format("--jobs {}: must be at least 1", o.jobs));
  mpi::Session session;
  if (session.active() && !o.vtk.empty()) throw mix::InputError("--vtk writes on one machine: run without mpirun/srun");
  const auto runner = mpi::runner(session, "mixtool dem predict");
  dem::ReplicateRequest request{mix, s, o.replicates, o.jobs, o.state, o.resume, {}};
  if (session.active())
    request.on_finished = [t0 = std::chrono::steady_clock::now()](std::size_t k, std::size_t n, const std::string& key,
                                                                  double seconds) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << fmt::format("mixtool dem predict: replicate {}/{} ({}) done ({:.1f} s); {:.0f} s elapsed\n", k, n, key,
                               seconds, el);
    };
  const auto started = std::chrono::steady_clock::now();
  const auto run = dem::predict_replicates(request, *runner);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (!run) return;  // an MPI worker rank: rank 0 reports
  if (run->from_state > 0)
    std::cerr << fmt::format("mixtool dem predict: {} of {} replicates from the state file {}\n", run->from_state,
                             o.replicates, o.state);
  const dem::ReplicateSummary& rs = run->summary;
  if (s.progress) std::cerr << "\n";
  for (const auto& [specimen, steps] : series)
    write_pvd(std::filesystem::path(o.vtk) / fmt::format("specimen{}.pvd", specimen), steps);
  double wall = 0, init = 0, loose = 0;
  for (const auto& run : rs.runs) {
    wall += run.wall_seconds;
    init += run.initial_percent_gmm / rs.runs.size();
    loose += run.loose_percent_gmm / rs.runs.size();
  }

  mix::io::Document doc;
  doc.preamble.push_back(fmt::format("mixtool dem predict: {} (Pb {} %, Gsb {}, Gb {}, Gmm {}), {} replicate(s), seeds {}..{}",
                                     o.gradation, o.pb, o.gsb, o.gb, o.gmm, o.replicates, o.seed, o.seed + o.replicates - 1));
  if (s.fines_jamming_fraction > 0 || s.fines_packing_ratio > 0) {
    const auto v = dem::mix_volumes(mix);
    const double jam = dem::fines_jamming_in_use(v, s);
    doc.preamble.push_back(
        s.fines_jamming_fraction > 0
            ? fmt::format("FAM composition law: fines jam at φ* = {:.6g} (V_fines/V_FAM of this mix {:.6g})", jam,
                          v.fines_fraction_of_fam)
            : fmt::format("FAM composition law: fines jam at φ* = {:.6g} = {:.6g} × their CPM packing {:.6g} (K = {:g}); "
                          "V_fines/V_FAM of this mix {:.6g}",
                          jam, s.fines_packing_ratio, v.fines_packing, dem::kFinesCompactionIndex, v.fines_fraction_of_fam));
  }
  const std::size_t nmould = s.extrapolation.mould_count();
  const double d_max = dem::maximum_size_mm(mix);
  if (nmould == 0) {
    doc.preamble.push_back("specimen: " + specimen_line(rs.runs.front(), s, d_max));
    add_diagnostics(doc, rs.runs.front(), s);
  } else {
    std::vector<std::string> ds;
    for (std::size_t k = 0; k < nmould; ++k) {
      doc.preamble.push_back(fmt::format("mould {}: {}", k + 1, specimen_line(rs.mould_runs[k], s, d_max)));
      ds.push_back(fmt::format("{:.1f}", rs.mould_runs[k].diameter_mm));
    }
    const auto largest = std::max_element(rs.mould_runs.begin(), rs.mould_runs.begin() + long(nmould),
                                          [](const auto& a, const auto& b) { return a.diameter_mm < b.diameter_mm; });
    doc.preamble.push_back(fmt::format(
        "mould-size extrapolation: per gyration and specimen seed, φ(D) = φ∞ − c/D (Fig 3.4) fitted to D = {} mm, "
        "evaluated at D = {:g} mm (~{} particles); numerics of the largest mould:",
        fmt::join(ds, " / "), s.extrapolation.target_diameter_mm, rs.runs.front().particles));
    add_diagnostics(doc, *largest, s);
  }
  // the specimens' own run times summed (the JSON's wall_seconds) exceed the elapsed time
  // when specimens run at once, and include those read back from a state file
  doc.preamble.push_back(fmt::format("loose (settled, coated) {:.2f} %Gmm; under {:g} kPa before gyrating (N = 0) {:.2f} %Gmm; "
                                     "wall time {:.1f} s (the specimens' own times summed: {:.1f} s)",
                                     loose, 600.0, init, elapsed, wall));
  mix::io::TextTable t;
  t.title = "Predicted gyratory compaction curve (%Gmm = 100 φ_vf, Eq 4.6)";
  t.id = "dem_curve";
  t.header = {"Gyration N", "%Gmm mean", "%Gmm SD", "%Gmm min", "%Gmm max", "Height mm", "Pressure kPa"};
  std::map<int, double> mmap;
  for (std::size_t i = 0; i < meas.n.size(); ++i) mmap[meas.n[i]] = meas.percent_gmm[i];
  // with extrapolation: each mould's mean over the replicates, the data of the 1/D fit
  std::vector<std::vector<double>> mould_mean(nmould, std::vector<double>(rs.gyration.size(), 0.0));
  for (std::size_t k = 0; k < nmould; ++k) {
    t.header.push_back(fmt::format("%Gmm D={:.0f}", rs.mould_runs[k].diameter_mm));
    for (int r = 0; r < o.replicates; ++r)
      for (std::size_t i = 0; i < rs.gyration.size(); ++i)
        mould_mean[k][i] += rs.mould_runs[std::size_t(r) * nmould + k].percent_gmm[i] / o.replicates;
  }
  if (!meas.n.empty()) {
    t.header.push_back("Measured %Gmm");
    t.header.push_back("Difference %Gmm");
  }
  nlohmann::json jc = nlohmann::json::array();
  for (std::size_t i = 0; i < rs.gyration.size(); ++i) {
    double h = 0, p = 0;
    for (const auto& run : rs.runs) {
      h += run.height_mm[i] / rs.runs.size();
      p += run.pressure_kPa[i] / rs.runs.size();
    }
    std::vector<Cell> row{Cell::integer(rs.gyration[i]), Cell::fixed(rs.mean[i], 2), Cell::fixed(rs.stdev[i], 2),
                          Cell::fixed(rs.min[i], 2), Cell::fixed(rs.max[i], 2), Cell::fixed(h, 2), Cell::fixed(p, 1)};
    nlohmann::json jr{{"gyration", rs.gyration[i]}, {"percent_gmm_mean", mix::io::json_number(rs.mean[i])},
                      {"percent_gmm_sd", mix::io::json_number(rs.stdev[i])}, {"percent_gmm_min", rs.min[i]},
                      {"percent_gmm_max", rs.max[i]}, {"height_mm", h}, {"pressure_kPa", p}};
    if (nmould > 0) {
      nlohmann::json jm = nlohmann::json::array();
      for (std::size_t k = 0; k < nmould; ++k) {
        row.push_back(Cell::fixed(mould_mean[k][i], 2));
        jm.push_back({{"diameter_mm", rs.mould_runs[k].diameter_mm}, {"percent_gmm_mean", mould_mean[k][i]}});
      }
      jr["moulds"] = jm;
    }
    if (!meas.n.empty()) {
      auto it = mmap.find(rs.gyration[i]);
      if (it != mmap.end()) {
        row.push_back(Cell::fixed(it->second, 2));
        row.push_back(Cell::fixed(rs.mean[i] - it->second, 2));
        jr["measured_percent_gmm"] = it->second;
      } else {
        row.push_back(Cell::blank());
        row.push_back(Cell::blank());
      }
    }
    t.rows.push_back(row);
    jc.push_back(jr);
  }
  doc.json["curve"] = jc;
  // φ_vf > 1 means the coarse skeleton has squeezed out more FAM volume than exists: only
  // the FAM air dilation conserves the FAM volume; without it (--air-dilation 0, or the
  // Newtonian / no lubrication) the pair forces alone do not.
  for (std::size_t i = 0; i < rs.gyration.size(); ++i)
    if (rs.mean[i] > 100.0) {
      t.notes.push_back(fmt::format("warning: the predicted mean exceeds 100 %Gmm from gyration {} on: the FAM volume is not "
                                    "conserved with these settings (FAM air dilation off, or a non-FAM law), the curve "
                                    "beyond is not physical",
                                    rs.gyration[i]));
      doc.json["exceeds_100_percent_at"] = rs.gyration[i];
      break;
    }
  {
    // FAM solver terminations over every simulated specimen (each mould of an extrapolation)
    const auto& specimens = rs.mould_runs.empty() ? rs.runs : rs.mould_runs;
    std::size_t solves = 0, limit = 0, broke = 0;
    bool flagged = false;
    for (const auto& run : specimens) {
      solves += run.fam_solves;
      limit += run.fam_iteration_limit;
      broke += run.fam_breakdown;
      flagged = flagged || run.fam_solver_flagged;
    }
    doc.json["fam_solver"] = {{"solves", solves}, {"iteration_limit", limit}, {"breakdown", broke}, {"flagged", flagged}};
    if (flagged)
      std::cerr << fmt::format(
          "mixtool dem: warning: {} of {} FAM solves stopped at the iteration limit and {} broke down (more than {:g} % "
          "in a specimen): the FAM drag is not converged; lower --time-compression or --fam-scale\n",
          limit, solves, broke, 100 * s.checks.max_solver_limit_fraction);
  }
  doc.json["initial_percent_gmm"] = init;
  doc.json["loose_percent_gmm"] = loose;
  const auto& f = rs.runs.front();
  doc.json["diagnostics"] = {{"particles", f.particles}, {"spheres", f.spheres}, {"diameter_mm", f.diameter_mm},
                             {"d_max_mm", f.d_max_mm}, {"coating_mm", f.coating_mm}, {"dt_s", f.dt_s},
                             {"rayleigh_time_s", f.rayleigh_time_s}, {"inertial_number", f.inertial_number},
                             {"viscous_number", f.viscous_number}, {"mean_overlap_ratio", f.mean_overlap_ratio},
                             {"max_overlap_ratio", f.max_overlap_ratio},
                             {"steps", f.steps}, {"wall_seconds", wall}, {"replicates", o.replicates}, {"seed", o.seed},
                             {"fam_scale", s.fam_scale}, {"friction", s.material.friction},
                             {"stiffness_reduction", s.stiffness_reduction}, {"angle_deg", s.tilt_deg},
                             {"rpm", s.rpm}, {"fam_bingham_number", s.fam_bingham_number}};
  doc.json["diagnostics"]["max_size_mm"] = d_max;  // the gradation's d_max (--mould-dmax's unit)
  if (!meas.n.empty()) {
    const double rmse = dem::curve_rmse(rs.gyration, rs.mean, meas.n, meas.percent_gmm);
    doc.json["measured"] = meas.label;
    doc.json["rmse_percent_gmm"] = rmse;
    t.notes.push_back(fmt::format("RMSE against {} over the common gyrations: {:.2f} %Gmm", meas.label, rmse));
    // the rate of compaction, which a calibration on one mix does not carry to another
    // (docs/dem/validation.md, What limits the blind prediction)
    const auto common = dem::common_gyrations(rs.gyration, rs.mean, meas.n, meas.percent_gmm);
    if (common.n.size() >= 2) {
      const auto p = mix::compaction::compaction_slope(common.n, common.predicted);
      const auto m = mix::compaction::compaction_slope(common.n, common.measured);
      doc.json["compaction_slope"] = {{"predicted_percent_gmm_per_log10_n", p.slope},
                                      {"measured_percent_gmm_per_log10_n", m.slope},
                                      {"gyrations", common.n.size()}};
      t.notes.push_back(fmt::format("Compaction slope over the common gyrations (%Gmm per log10 N): predicted {:.2f}, "
                                    "measured {:.2f}",
                                    p.slope, m.slope));
    }
  }
  doc.tables.push_back(t);
  emit(doc, o.out);
}

void run_calibrate(const DemOptions& o) {
  const auto mix = mix_from(o);
  auto s = settings_from(o);
  dem::validate_settings(mix, s);
  const Measured meas = load_measured(o, o.gyrations);
  if (meas.n.empty()) throw mix::InputError("dem calibrate needs a measured curve: --measured FILE or --measured-model FILE --curve NAME");
  dem::CalibrationSettings cs;
  cs.fit_fam_scale = cs.fit_friction = cs.fit_shape_ratio = false;
  for (const auto& p : split_list(o.fit)) {
    if (p == "fam_scale") cs.fit_fam_scale = true;
    else if (p == "friction") cs.fit_friction = true;
    else if (p == "shape_ratio") cs.fit_shape_ratio = true;
    else throw mix::InputError(fmt::format("--fit '{}': choose among fam_scale, friction, shape_ratio", p));
  }
  cs.max_evaluations = o.max_evaluations;
  cs.initial_step = o.initial_step;
  cs.replicates = o.replicates;
  cs.on_evaluation = [](int k, double rmse, const std::vector<double>& row) {
    std::cerr << fmt::format("mixtool dem calibrate: evaluation {}: fam_scale {:.4g}, friction {:.4g}, shape ratio {:.3g} -> RMSE {:.3f} %Gmm\n",
                             k, row[0], row[1], row[2], rmse);
  };
  // one specimen of one evaluation per task: serially, --jobs at once, or under
  // mpirun/srun rank 0 searches and hands each evaluation's specimens to the workers
  if (o.jobs < 0) throw mix::InputError(fmt::format("--jobs {}: must be at least 1", o.jobs));
  mpi::Session session;
  const auto runner = mpi::runner(session, "mixtool dem calibrate");
  if (o.resume && o.state.empty()) throw mix::InputError("--resume needs --state FILE");
  const auto found = dem::calibrate(mix, s, meas.n, meas.percent_gmm, cs, *runner, {o.jobs, o.state, o.resume});
  if (!found) return;  // an MPI worker rank: rank 0 reports
  const auto& res = found->result;
  if (found->from_state > 0)
    std::cerr << fmt::format("mixtool dem calibrate: {} of {} specimens from the state file {} ({} run now)\n",
                             found->from_state, found->from_state + found->ran, o.state, found->ran);
  mix::io::Document doc;
  doc.preamble.push_back(fmt::format("mixtool dem calibrate: {} against {}, {} evaluations × {} replicate(s), Nelder–Mead",
                                     o.gradation, meas.label, res.evaluations, o.replicates));
  if (!s.extrapolation.particles.empty())
    doc.preamble.push_back(fmt::format("each specimen: the 1/D law (Fig 3.4) from moulds of {} particles, evaluated at D = {:g} mm",
                                       fmt::join(s.extrapolation.particles, " / "), s.extrapolation.target_diameter_mm));
  if (!s.extrapolation.diameters_dmax.empty())
    doc.preamble.push_back(fmt::format("each specimen: the 1/D law (Fig 3.4) from moulds of {} d_max, evaluated at D = {:g} mm",
                                       fmt::join(s.extrapolation.diameters_dmax, " / "), s.extrapolation.target_diameter_mm));
  mix::io::TextTable best;
  best.title = "Calibrated parameters";
  best.id = "dem_calibration";
  best.header = {"Parameter", "Value"};
  best.rows.push_back({"fam_scale", Cell::sig(res.fam_scale, 4)});
  best.rows.push_back({"friction", Cell::sig(res.friction, 4)});
  best.rows.push_back({"shape_ratio R2/R1", Cell::sig(res.shape_ratio, 4)});
  best.rows.push_back({"RMSE %Gmm", Cell::fixed(res.rmse, 3)});
  mix::io::TextTable hist;
  hist.title = "Evaluations";
  hist.id = "dem_evaluations";
  hist.header = {"Evaluation", "fam_scale", "friction", "shape_ratio", "RMSE %Gmm"};
  nlohmann::json jh = nlohmann::json::array();
  for (std::size_t i = 0; i < res.history.size(); ++i) {
    const auto& h = res.history[i];
    hist.rows.push_back({Cell::integer(long(i + 1)), Cell::sig(h[0], 4), Cell::sig(h[1], 4), Cell::sig(h[2], 3), Cell::fixed(h[3], 3)});
    jh.push_back({{"fam_scale", h[0]}, {"friction", h[1]}, {"shape_ratio", h[2]}, {"rmse_percent_gmm", h[3]}});
  }
  mix::io::TextTable curve;
  curve.title = "Best curve";
  curve.id = "dem_best_curve";
  curve.header = {"Gyration N", "%Gmm mean", "Measured %Gmm"};
  std::map<int, double> mmap;
  for (std::size_t i = 0; i < meas.n.size(); ++i) mmap[meas.n[i]] = meas.percent_gmm[i];
  for (std::size_t i = 0; i < res.best.gyration.size(); ++i) {
    const auto it = mmap.find(res.best.gyration[i]);
    curve.rows.push_back({Cell::integer(res.best.gyration[i]), Cell::fixed(res.best.mean[i], 2),
                          it != mmap.end() ? Cell::fixed(it->second, 2) : Cell::blank()});
  }
  doc.tables = {best, hist, curve};
  doc.notes.push_back(fmt::format("Predict another mix with: --fam-scale {:.4g} --friction {:.4g} --shape-ratio {:.4g}",
                                  res.fam_scale, res.friction, res.shape_ratio));
  doc.json = {{"fam_scale", res.fam_scale}, {"friction", res.friction}, {"shape_ratio", res.shape_ratio},
              {"rmse_percent_gmm", res.rmse}, {"evaluations", res.evaluations}, {"history", jh},
              {"measured", meas.label}};
  emit(doc, o.out);
}

// --full-size: the library's full-size settings for every option not given explicitly
void apply_full_size(DemOptions& o, CLI::App* cmd) {
  if (!o.full_size) return;
  const auto f = dem::full_size_settings();
  auto unset = [&](const char* name) { return cmd->get_option(name)->count() == 0; };
  if (unset("--extrapolate-from"))
    o.extrapolate_from = fmt::format("{}", fmt::join(f.extrapolation.particles, ","));
  if (unset("--diameter-mm")) o.diameter_mm = f.extrapolation.target_diameter_mm;
  if (unset("--fam-scale")) o.fam_scale = f.fam_scale;
  if (unset("--friction")) o.friction = f.material.friction;
  if (unset("--stiffness-reduction")) o.stiffness_reduction = f.stiffness_reduction;
}

void add_common(CLI::App* cmd, DemOptions& o) {
  add_csv_options(cmd, o.in);
  add_output_options(cmd, o.out);
  cmd->add_option("--gradation", o.gradation, "Gradation CSV: sieve_mm, percent_passing [, blend]")->required();
  cmd->add_option("--blend", o.blend, "Blend to use when the gradation file has a 'blend' column");
  cmd->add_option("--pb", o.pb, "Binder content, % of total mix")->required();
  cmd->add_option("--gsb", o.gsb, "Aggregate bulk specific gravity")->required();
  cmd->add_option("--gb", o.gb, "Binder specific gravity")->required();
  cmd->add_option("--gmm", o.gmm, "Maximum specific gravity")->required();
  cmd->add_option("--cut-mm", o.cut_mm, "Sieve separating explicit coarse particles from the FAM, mm")->capture_default_str();
  cmd->add_option("--gyrations", o.gyrations, "Number of gyrations")->capture_default_str();
  auto* np = cmd->add_option("--particles", o.particles,
                             "Number of coarse particles, at least 20 (sets the mould diameter; default: the mould of "
                             "--mould-dmax)")
                 ->check(CLI::Range(std::size_t(20), std::size_t(400000)));
  auto* nd = cmd->add_option("--diameter-mm", o.diameter_mm, "Mould diameter, mm (sets the particle count; 150 = full size)");
  np->excludes(nd);
  cmd->add_option("--extrapolate-from", o.extrapolate_from,
                  "Mould-size extrapolation: particle counts of two or more small moulds (e.g. 300,1000) whose curves "
                  "are extrapolated in 1/D to --diameter-mm (default 150); none = simulate that mould itself")
      ->capture_default_str()
      ->excludes(np);
  auto* ef = cmd->get_option("--extrapolate-from");
  auto* md = cmd->add_option("--mould-dmax", o.mould_dmax,
                             fmt::format("Mould diameter in multiples of the gradation's maximum size d_max (at least 2; "
                                         "sets the particle count; the report's chamber study converges from 7.07); "
                                         "default {:g}, the mould the defaults were calibrated in (Cat 3 N50's 300 "
                                         "particles)",
                                         kDefaults.mould_diameter_dmax));
  md->excludes(np)->excludes(nd)->excludes(ef);
  auto* ed = cmd->add_option("--extrapolate-dmax", o.extrapolate_dmax,
                             "Mould-size extrapolation from two or more moulds sized in d_max (e.g. 3.4,5), in 1/D to "
                             "--diameter-mm (default 150)");
  ed->excludes(np)->excludes(ef)->excludes(md);
  const auto fs = dem::full_size_settings();
  cmd->add_flag("--full-size", o.full_size,
                fmt::format("Predict the 150 mm specimen: --extrapolate-from 300,2000 --diameter-mm 150 with the "
                            "full-size calibration (--fam-scale {:g} --friction {:g}, made at --stiffness-reduction "
                            "{:g}); options given explicitly win",
                            fs.fam_scale, fs.material.friction, fs.stiffness_reduction))
      ->excludes(np)
      ->excludes(md)
      ->excludes(ed);
  cmd->add_option("--shape", o.shape, "Particle shape: composite (Section 4.3.1) or sphere")->capture_default_str();
  cmd->add_option("--shape-ratio", o.shape_ratio, "Composite R2/R1 (0.5 gives S = 0.117, Eq 4.1)")->capture_default_str();
  cmd->add_option("--viscosity-cP", o.viscosity_cp, "Binder viscosity at compaction temperature, cP")->capture_default_str();
  cmd->add_option("--lubrication", o.lubrication, "Non-contact law: fam (Eqs 3.11-3.18), newtonian (3.3-3.4) or none")
      ->capture_default_str();
  cmd->add_option("--fam-scale", o.fam_scale, "Multiplier on the FAM stresses (calibration parameter)")->capture_default_str();
  cmd->add_option("--air-dilation", o.air_dilation,
                  "FAM air dilation x_air = beta V_air/V_FAM (FAM volume conservation); 0 = flow dilation only")
      ->capture_default_str();
  cmd->add_option("--fines-jamming", o.fines_jamming,
                  "Solid fraction phi* at which the FAM's fines jam: x_air = beta [phi* (V_FAM + V_air)/V_fines - 1]; "
                  "0 = x_air = beta V_air/V_FAM")
      ->capture_default_str();
  cmd->add_option("--fines-packing-ratio", o.fines_packing_ratio,
                  fmt::format("phi* from the fines' own packing: phi* = this x their CPM packing density (de Larrard, "
                              "K = 9); {:.6g} gives Indiana Cat 3 N50 its calibrated phi*; 0 = off",
                              mix::dem::kFinesPackingRatioCat3))
      ->capture_default_str();
  cmd->add_option("--fam-bingham", o.fam_bingham,
                  "Bingham number of the FAM at a 1.25 degree gyration at 30 rpm (yield stress over viscous stress): "
                  "its viscosity follows the gyration's shear rate; 0 = a Newtonian FAM")
      ->capture_default_str();
  cmd->add_option("--friction", o.friction, "Particle-particle friction coefficient")->capture_default_str();
  cmd->add_option("--wall-friction", o.wall_friction, "Particle-wall friction coefficient")->capture_default_str();
  cmd->add_option("--restitution", o.restitution, "Coefficient of restitution")->capture_default_str();
  cmd->add_option("--angle-deg", o.angle_deg,
                  "Angle of gyration, degrees: the mould axis's tilt (AASHTO T 312: 1.16 internal)")
      ->capture_default_str();
  cmd->add_option("--rpm", o.rpm, "Speed of gyration, gyrations per minute (AASHTO T 312: 30)")->capture_default_str();
  cmd->add_option("--time-compression", o.time_compression, "Time compression factor k (viscosity divided by k)")
      ->capture_default_str();
  cmd->add_option("--stiffness-reduction", o.stiffness_reduction, "Young's modulus divided by this")->capture_default_str();
  cmd->add_option("--dt-fraction", o.dt_fraction, dt_fraction_help())->capture_default_str();
  cmd->add_option("--seed", o.seed, "Random seed of the first specimen")->capture_default_str();
  cmd->add_option("--replicates", o.replicates, "Random specimens (seeds seed, seed+1, ...)")->capture_default_str();
  cmd->add_option("--threads", o.threads,
                  "Threads: specimens run in parallel, one thread each, when there are at least as many specimens "
                  "(replicates x moulds) as threads, else each specimen uses them all; results do not depend on it")
      ->capture_default_str();
  cmd->add_option("--measured", o.measured, "Measured curve CSV: gyration, percent_gmm [, specimen] (averaged)");
  cmd->add_option("--measured-model", o.measured_model, "Eq 4.4 parameters CSV: curve, phi_0, b, tau_0 (with --curve)");
  cmd->add_option("--curve", o.curve, "Curve name in --measured-model, e.g. Cat3:N50");
}

}  // namespace

void register_dem(CLI::App& app) {
  auto* dem_cmd = app.add_subcommand("dem", "Discrete element model of gyratory compaction: predict, calibrate");
  dem_cmd->require_subcommand(1);
  auto po = std::make_shared<DemOptions>();
  auto* predict = dem_cmd->add_subcommand("predict", "Predict the gyratory compaction curve %Gmm(N) of a gradation");
  add_common(predict, *po);
  predict->add_option("--vtk", po->vtk, "Directory for per-gyration VTP particle snapshots (ParaView)");
  predict->add_option("--jobs", po->jobs,
                      "Replicates at once on this machine, --threads split between them (default: min(replicates, "
                      "threads), or all replicates, one thread each, when there are more than threads but fewer than "
                      "twice as many); under mpirun/srun rank 0 hands replicates to the other ranks");
  predict->add_option("--state", po->state, "State file: each finished replicate is appended as it completes");
  predict->add_flag("--resume", po->resume,
                    "Continue the run of --state FILE (finished replicates are not run again); starts it when the file "
                    "does not exist");
  predict->callback([po, predict] {
    apply_full_size(*po, predict);
    if (predict->get_option("--particles")->count() > 0) po->extrapolate_from = "none";  // one mould of that size
    run_guarded([&] { in_cli_terms([&] { run_predict(*po); }); });
  });

  auto co = std::make_shared<DemOptions>();
  co->gyrations = 50;
  co->replicates = 2;
  auto* cal = dem_cmd->add_subcommand("calibrate", "Fit up to three DEM parameters to one measured compaction curve");
  add_common(cal, *co);
  cal->add_option("--fit", co->fit, "Parameters to fit: fam_scale, friction, shape_ratio (comma list)")->capture_default_str();
  cal->add_option("--max-evaluations", co->max_evaluations, "Budget of DEM evaluations (each = replicates specimens)")
      ->capture_default_str();
  cal->add_option("--jobs", co->jobs,
                  "Specimens of an evaluation at once on this machine, --threads split between them (default: "
                  "min(replicates, threads), or all, one thread each, with more than threads but fewer than twice as "
                  "many); under mpirun/srun rank 0 runs the search and hands the specimens to the "
                  "other ranks");
  cal->add_option("--state", co->state, "State file: each finished specimen of each evaluation is appended as it completes");
  cal->add_flag("--resume", co->resume,
                "Continue the calibration of --state FILE (the search replays the finished specimens, runs the rest); "
                "starts it when the file does not exist");
  cal->add_option("--initial-step", co->initial_step,
                  "Starting simplex step in log(fam_scale), log(friction), logit(shape ratio); ~0.2 refines a known point")
      ->capture_default_str();
  cal->callback([co, cal] {
    apply_full_size(*co, cal);
    if (cal->get_option("--particles")->count() > 0) co->extrapolate_from = "none";
    run_guarded([&] { in_cli_terms([&] { run_calibrate(*co); }); });
  });
}

}  // namespace mixtool
