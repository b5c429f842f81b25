// mixtool design STOCKPILES.csv: candidate blends × binder contents × specimens through
// the DEM, the Pb at the target air voids, Superpave criteria, ranking (mix::design).
// Tasks run serially, concurrently (--jobs), or under MPI (mpirun/srun), and resume from
// a state file (--state, --resume).
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "cli_common.hpp"
#include "mix/design.hpp"
#include "mix/error.hpp"
#include "mix/io/figure.hpp"
#include "mix/io/gradation_table.hpp"
#include "mix/io/output.hpp"
#include "mix/report/design.hpp"
#include "mix/tasks/checkpoint.hpp"
#include "task_mpi.hpp"

namespace mixtool {
namespace {

namespace ds = mix::design;
namespace gr = mix::gradation;

const mix::dem::GyratorySettings kDem{};

struct Options {
  InputOptions in;
  OutputOptions out;
  std::string group, bounds, limits, pb;
  std::optional<double> nmas, gse, gmm, gmm_pb, traffic;
  double gb = 0;
  std::optional<int> ninitial, ndesign, nmax;
  double target_va = 4.0;
  int candidates = 5, specimens = 1;
  std::uint64_t seed = 1, sample_seed = 1;
  // DEM
  std::size_t particles = 0;  // 0 = the DEM's default mould (the calibration's, in d_max)
  std::string shape = mix::dem::shape_name(kDem.shape);
  double shape_ratio = kDem.shape_ratio, fam_scale = kDem.fam_scale, friction = kDem.material.friction;
  double time_compression = kDem.time_compression, stiffness_reduction = kDem.stiffness_reduction;
  double dt_fraction = kDem.dt_fraction, viscosity_cp = kDem.viscosity_cP, cut_mm = 2.36;
  double fines_jamming = kDem.fines_jamming_fraction;
  double fines_packing_ratio = kDem.fines_packing_ratio;
  int threads = 1, jobs = 0;
  // tasks
  std::string state;
  bool resume = false;
  std::string figures, figure_formats = "svg";
};

double number(const std::string& s, const std::string& what) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw mix::InputError(fmt::format("{}: '{}' is not a number", what, s));
}

// --pb 4.5,5,5.5 (levels) or 4.5:5.5:0.5 (range LOW:HIGH:STEP)
std::vector<double> pb_levels(const std::string& s) {
  std::vector<double> v;
  if (s.find(':') != std::string::npos) {
    std::vector<double> p;
    std::size_t a = 0;
    for (;;) {
      const auto b = s.find(':', a);
      p.push_back(number(s.substr(a, b - a), "--pb"));
      if (b == std::string::npos) break;
      a = b + 1;
    }
    if (p.size() != 3 || !(p[2] > 0) || !(p[1] > p[0]))
      throw mix::InputError(fmt::format("--pb '{}': a range is LOW:HIGH:STEP with LOW < HIGH and STEP > 0, e.g. 4.5:6:0.5", s));
    const int n = int(std::floor((p[1] - p[0]) / p[2] + 1e-9));
    if (n > 50) throw mix::InputError(fmt::format("--pb '{}': more than 50 levels", s));
    for (int i = 0; i <= n; ++i) v.push_back(p[0] + i * p[2]);
  } else {
    for (const auto& x : split_list(s)) v.push_back(number(x, "--pb"));
  }
  return v;
}

ds::Request request_from(const Options& o) {
  ds::Request r;
  const std::string text = mix::io::read_file(o.in.file);
  const auto set = mix::io::gradations_from_table(mix::io::read_csv(text, o.in.file == "-" ? "<stdin>" : o.in.file, csv_options(o.in)), o.group);
  r.stockpiles = set.gradations;
  r.gsb = set.gsb;
  if (!o.bounds.empty()) {
    r.bounds.assign(r.stockpiles.size(), {});
    for (const auto& item : split_list(o.bounds)) {
      const auto c2 = item.rfind(':');
      const auto c1 = c2 == std::string::npos || c2 == 0 ? std::string::npos : item.rfind(':', c2 - 1);
      if (c1 == std::string::npos) throw mix::InputError(fmt::format("--bounds: '{}' is not STOCKPILE:LOW:HIGH", item));
      const std::string name = item.substr(0, c1), lo = item.substr(c1 + 1, c2 - c1 - 1), hi = item.substr(c2 + 1);
      std::size_t k = 0;
      while (k < r.stockpiles.size() && r.stockpiles[k].name != name) ++k;
      if (k == r.stockpiles.size()) throw mix::InputError(fmt::format("--bounds: no stockpile '{}' in {}", name, o.in.file));
      if (!lo.empty()) r.bounds[k].lower_pct = number(lo, "--bounds");
      if (!hi.empty()) r.bounds[k].upper_pct = number(hi, "--bounds");
    }
  }
  if (!o.limits.empty()) {
    const auto t = load_table(o.limits, o.in);
    r.limits = mix::io::gradation_limits(t);
  }
  r.nmas_mm = o.nmas;
  r.gb = o.gb;
  r.pb_levels_pct = pb_levels(o.pb);
  r.gse = o.gse;
  r.measured_gmm = o.gmm;
  r.measured_pb_pct = o.gmm_pb;
  if (o.gmm && !o.gmm_pb) throw mix::InputError("--gmm needs --gmm-pb, the binder content it was measured at");
  r.levels.traffic_esals_million = o.traffic;
  r.levels.ninitial = o.ninitial;
  r.levels.ndesign = o.ndesign;
  r.levels.nmax = o.nmax;
  r.target_va_pct = o.target_va;
  r.candidates = o.candidates;
  r.specimens = o.specimens;
  r.seed = o.seed;
  r.sample_seed = o.sample_seed;
  r.coarse_cut_mm = o.cut_mm;
  auto& d = r.dem;
  d.particles = o.particles;
  d.shape = mix::dem::parse_shape(o.shape, "--shape");
  d.shape_ratio = o.shape_ratio;
  d.fam_scale = o.fam_scale;
  d.fines_jamming_fraction = o.fines_jamming;
  d.fines_packing_ratio = o.fines_packing_ratio;
  d.material.friction = o.friction;
  d.time_compression = o.time_compression;
  d.stiffness_reduction = o.stiffness_reduction;
  d.dt_fraction = o.dt_fraction;
  d.viscosity_cP = o.viscosity_cp;
  if (o.threads < 1 || o.threads > 64) throw mix::InputError("--threads must be 1..64");
  d.threads = o.threads;
  return r;
}


// The figures of the design (mix::report::design_figures) written to --figures DIR.
void write_figures(const Options& o, const ds::Request& r, const ds::Result& res, mix::io::Document& doc) {
  const auto formats = mix::io::figure_formats(o.figure_formats);
  std::filesystem::create_directories(o.figures);
  const std::filesystem::path dir(o.figures);
  for (const auto& f : mix::report::design_figures(r, res)) (void)mix::io::write_figure(f.figure, dir / f.name, formats);
  doc.notes.push_back(fmt::format("Figures in {}: design_gradations, design_pb_va, design_curves ({})", o.figures,
                                  fmt::join(formats, ", ")));
}

void report(const Options& o, const ds::Request& r, const ds::Result& res, const mix::report::DesignRunInfo& info) {
  auto doc = mix::report::design_document(r, res, info);
  for (auto& t : doc.tables)  // the library's hint names the request's field
    for (auto& n : t.notes)
      if (const auto at = n.find("(use specimens = 3)"); at != std::string::npos) n.replace(at, 19, "(use --specimens 3)");
  if (!o.figures.empty()) write_figures(o, r, res, doc);
  emit(doc, o.out);
}

void run(const Options& o) {
  (void)mix::io::figure_formats(o.figure_formats);
  if (!o.figures.empty()) mix::io::require_gnuplot("--figures");
  if (o.resume && o.state.empty()) throw mix::InputError("--resume needs --state FILE");
  mpi::Session session;  // MPI_Init under mpirun/srun
  const auto r = request_from(o);
  const auto p = ds::make_plan(r);
  const auto c = ds::generate_candidates(r, p);
  const auto t = ds::plan_tasks(r, p, c);
  std::vector<std::string> keys;
  for (const auto& x : t) keys.push_back(x.key);
  const bool coordinator = session.rank() == 0;
  std::unique_ptr<mix::tasks::StateFile> state;
  std::vector<std::optional<mix::tasks::Output>> done(t.size());
  if (!o.state.empty() && coordinator) {
    state = std::make_unique<mix::tasks::StateFile>(o.state, mix::tasks::fingerprint(ds::canonical_text(r, p, c)), keys, o.resume);
    done = state->finished();
  }
  const std::size_t from_state = state ? state->finished_count() : 0;
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = o.jobs > 0 ? o.jobs : mix::tasks::concurrent_tasks(t.size() - from_state, r.dem.threads, cores);
  mix::tasks::Options to;
  to.concurrent = jobs;
  std::size_t ran = 0;
  const auto t0 = std::chrono::steady_clock::now();
  to.on_finished = [&](std::size_t i, const mix::tasks::Output& out) {
    if (state) state->append(i, out);
    ++ran;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t left = t.size() - from_state - ran;
    std::cerr << fmt::format("mixtool design: task {}/{} {} done ({:.1f} s); {:.0f} s elapsed, ETA {:.0f} s\n",
                             from_state + ran, t.size(), t[i].key, out.seconds, el, ran ? el * double(left) / double(ran) : 0.0);
  };
  const mix::tasks::Work work = [&](std::size_t i) { return ds::run_task(r, p, c, t[i]); };
  std::vector<mix::tasks::Output> outputs;
  if (session.active()) {
    outputs = session.run(t.size(), work, done, to, keys, "mixtool design");
    if (!coordinator) return;  // workers print nothing
  } else {
    outputs = mix::tasks::run_local(t.size(), work, done, to);
  }
  const auto res = ds::evaluate(r, p, c, t, outputs);
  report(o, r, res, {o.in.file, ran, from_state, session.size(), jobs});
}

}  // namespace

void register_design(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("design",
                                 "Mix design with the DEM: candidate blends x binder contents, Pb at the target air voids, "
                                 "Superpave criteria, ranking; concurrent, MPI (mpirun/srun) and resumable");
  add_input_options(cmd, o->in);
  add_output_options(cmd, o->out);
  cmd->add_option("--group", o->group, "Stockpile column of the input (default: stockpile, name, ...)");
  cmd->add_option("--bounds", o->bounds, "Proportion bounds STOCKPILE:LOW:HIGH,... in % (LOW or HIGH may be empty)");
  cmd->add_option("--nmas", o->nmas, "Nominal maximum aggregate size, mm (M 323 control points, VMA/VFA/DP limits)")->required();
  cmd->add_option("--limits", o->limits, "Explicit gradation limits CSV: sieve_mm, min_pct, max_pct (instead of M 323's)");
  cmd->add_option("--gb", o->gb, "Binder specific gravity")->required();
  cmd->add_option("--pb", o->pb, "Binder contents, % of mix: levels 4.5,5,5.5 or a range LOW:HIGH:STEP")->required();
  auto* gse = cmd->add_option("--gse", o->gse, "Effective specific gravity of the aggregate");
  auto* gmm = cmd->add_option("--gmm", o->gmm, "A measured Gmm (with --gmm-pb), from which Gse follows (AASHTO R 35)");
  gse->excludes(gmm);
  cmd->add_option("--gmm-pb", o->gmm_pb, "Binder content of the measured --gmm, % of mix");
  cmd->add_option("--traffic", o->traffic, "Design traffic, million ESALs (gyration levels, VFA range; default 10)");
  cmd->add_option("--ninitial", o->ninitial, "Ninitial (overrides the traffic level's)");
  cmd->add_option("--ndesign", o->ndesign, "Ndesign (overrides the traffic level's)");
  cmd->add_option("--nmax", o->nmax, "Nmax: the DEM compacts to it (overrides the traffic level's)");
  cmd->add_option("--target-va", o->target_va, "Target air voids at Ndesign, %")->capture_default_str();
  cmd->add_option("--candidates", o->candidates, "Candidate blends K (the optimised one + K-1 across the feasible region)")->capture_default_str();
  cmd->add_option("--specimens", o->specimens, "DEM specimens R per candidate and Pb (seeds seed, seed+1, ...)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the first specimen (the same seeds for every candidate)")->capture_default_str();
  cmd->add_option("--sample-seed", o->sample_seed, "Seed of the candidate sampler")->capture_default_str();
  cmd->add_option("--particles", o->particles,
                  fmt::format("DEM coarse particles per specimen, at least 20 (default: the DEM's mould, {:g} times "
                              "each candidate's maximum size d_max, the calibration's)",
                              mix::dem::kCalibrationMouldDmax))
      ->check(CLI::Range(std::size_t(20), std::size_t(400000)));
  cmd->add_option("--shape", o->shape, "Particle shape: composite or sphere")->capture_default_str();
  cmd->add_option("--shape-ratio", o->shape_ratio, "Composite R2/R1")->capture_default_str();
  cmd->add_option("--fam-scale", o->fam_scale, "Multiplier on the FAM stresses (calibration)")->capture_default_str();
  cmd->add_option("--friction", o->friction, "Particle-particle friction (calibration)")->capture_default_str();
  cmd->add_option("--fines-jamming", o->fines_jamming,
                  "FAM composition law: solid fraction phi* at which the FAM's fines jam (0 = x_air = V_air/V_FAM; "
                  "0.7473 gives the steeper, volumetric binder response, docs/dem/validation.md)")
      ->capture_default_str();
  cmd->add_option("--fines-packing-ratio", o->fines_packing_ratio,
                  fmt::format("FAM composition law with phi* from each blend's own fines: phi* = this x their CPM "
                              "packing (K = 9); {:.6g} keeps Indiana Cat 3 N50's phi*; 0 = off",
                              mix::dem::kFinesPackingRatioCat3))
      ->capture_default_str();
  cmd->add_option("--time-compression", o->time_compression, "Time compression factor k")->capture_default_str();
  cmd->add_option("--stiffness-reduction", o->stiffness_reduction, "Young's modulus divided by this")->capture_default_str();
  cmd->add_option("--dt-fraction", o->dt_fraction, dt_fraction_help())->capture_default_str();
  cmd->add_option("--viscosity-cP", o->viscosity_cp, "Binder viscosity at compaction temperature, cP")->capture_default_str();
  cmd->add_option("--cut-mm", o->cut_mm, "Sieve separating explicit particles from the FAM, mm")->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads per task (results do not depend on it)")->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "Tasks at once on this machine (default: cores / threads; ignored under MPI)");
  cmd->add_option("--state", o->state, "State file: each finished task is appended as it completes");
  cmd->add_flag("--resume", o->resume, "Continue the run of --state FILE (finished tasks are not run again); starts it when the file does not exist");
  cmd->add_option("--figures", o->figures, "Directory for the figures (0.45-power chart, Pb-Va, curves)");
  cmd->add_option("--figure-format", o->figure_formats, "Figure formats: svg, png, pdf (comma list)")->capture_default_str();
  cmd->callback([o] { run_guarded([&] { run(*o); }); });
}

}  // namespace mixtool
