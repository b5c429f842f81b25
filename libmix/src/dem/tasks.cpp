// The DEM's specimens as tasks (mix/dem/tasks.hpp).
#include "mix/dem/tasks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>

#include "mix/error.hpp"
#include "mix/tasks/checkpoint.hpp"

namespace mix::dem {

namespace {

// Every field of a GyratoryResult as a number (counts are exact in a double).
void pack(const GyratoryResult& r, std::vector<double>& v) {
  v.push_back(double(r.gyration.size()));
  for (int g : r.gyration) v.push_back(g);
  for (const auto* a : {&r.percent_gmm, &r.height_mm, &r.pressure_kPa, &r.pressure_rms_kPa}) {
    if (a->size() != r.gyration.size()) throw NumericalError("a specimen's curves differ in length");
    v.insert(v.end(), a->begin(), a->end());
  }
  v.insert(v.end(), {r.loose_percent_gmm, r.initial_percent_gmm, double(r.particles), double(r.spheres), r.diameter_mm,
                     r.d_max_mm, r.d_mean_mm, r.coating_mm, r.coarse_cut_mm, r.phi_vol, r.rayleigh_time_s, r.dt_s,
                     r.inertial_number, r.viscous_number, r.mean_overlap_ratio, r.max_overlap_ratio, r.gyration_time_s,
                     double(r.steps), double(r.settle_steps), r.lubrication_iterations, r.wall_seconds,
                     r.settle_wall_seconds, double(r.rebuilds), r.contacts_per_particle, double(r.fam_solves),
                     double(r.fam_iteration_limit), double(r.fam_breakdown), r.fam_solver_flagged ? 1.0 : 0.0});
}
constexpr std::size_t kPackedScalars = 28;

GyratoryResult unpack(const std::vector<double>& v, std::size_t& at) {
  auto take = [&] {
    if (at >= v.size()) throw InputError("a replicate's record in the state file is cut short");
    return v[at++];
  };
  GyratoryResult r;
  const std::size_t n = std::size_t(take());
  if (n > v.size()) throw InputError("a replicate's record in the state file is malformed");
  for (std::size_t i = 0; i < n; ++i) r.gyration.push_back(int(take()));
  for (auto* a : {&r.percent_gmm, &r.height_mm, &r.pressure_kPa, &r.pressure_rms_kPa})
    for (std::size_t i = 0; i < n; ++i) a->push_back(take());
  double x[kPackedScalars];
  for (double& e : x) e = take();
  std::size_t k = 0;
  r.loose_percent_gmm = x[k++];
  r.initial_percent_gmm = x[k++];
  r.particles = std::size_t(x[k++]);
  r.spheres = std::size_t(x[k++]);
  for (double* d : {&r.diameter_mm, &r.d_max_mm, &r.d_mean_mm, &r.coating_mm, &r.coarse_cut_mm, &r.phi_vol,
                    &r.rayleigh_time_s, &r.dt_s, &r.inertial_number, &r.viscous_number, &r.mean_overlap_ratio,
                    &r.max_overlap_ratio, &r.gyration_time_s})
    *d = x[k++];
  r.steps = std::size_t(x[k++]);
  r.settle_steps = std::size_t(x[k++]);
  r.lubrication_iterations = x[k++];
  r.wall_seconds = x[k++];
  r.settle_wall_seconds = x[k++];
  r.rebuilds = std::size_t(x[k++]);
  r.contacts_per_particle = x[k++];
  r.fam_solves = std::size_t(x[k++]);
  r.fam_iteration_limit = std::size_t(x[k++]);
  r.fam_breakdown = std::size_t(x[k++]);
  r.fam_solver_flagged = x[k++] != 0;
  return r;
}

// Tasks at once here and threads per task: the machine's threads split between the
// tasks (docs/design.md, Tasks); a distributed runner's tasks each use all of them. By
// default as many tasks as threads, one thread each — and with more tasks than threads
// but fewer than twice as many, all of them at once, one thread each: the cores are then
// shared by the scheduler and the last task does not run alone (3 replicates on 2 cores
// end after 1.5 replicate-times instead of 2; a task has no barriers, so sharing a core
// costs only its time slices).
std::pair<int, int> split_threads(const tasks::Runner& runner, int jobs, std::size_t todo, int threads) {
  if (jobs < 0) throw InputError(fmt::format("jobs {}: must be at least 1 (0 = as many as threads)", jobs));
  threads = std::max(1, threads);
  const std::size_t t = std::size_t(threads), n = std::max<std::size_t>(1, todo);
  const int at_once = runner.processes() > 1 ? 1
                      : jobs > 0             ? jobs
                      : n > t && n < 2 * t   ? int(n)
                                             : int(std::min(n, t));
  return {at_once, std::max(1, threads / at_once)};
}

// One replicate (seed = settings.seed) as a task output; its wall time is the sum over
// its moulds'.
tasks::Output simulate_one(const MixDesign& mix, const GyratorySettings& st) {
  return replicate_output(simulate_replicates(mix, st, 1));
}

}  // namespace

tasks::Output replicate_output(const ReplicateSummary& one) {
  if (one.runs.size() != 1) throw InputError(fmt::format("replicate_output: {} runs, expected one replicate", one.runs.size()));
  tasks::Output out;
  pack(one.runs[0], out.values);
  for (const auto& m : one.mould_runs) pack(m, out.values);
  for (const auto& m : one.mould_runs) out.seconds += m.wall_seconds;
  if (one.mould_runs.empty()) out.seconds = one.runs[0].wall_seconds;
  return out;
}

void add_replicate(const tasks::Output& output, std::size_t moulds, ReplicateSummary& into) {
  std::size_t at = 0;
  into.runs.push_back(unpack(output.values, at));
  for (std::size_t k = 0; k < moulds; ++k) into.mould_runs.push_back(unpack(output.values, at));
  if (at != output.values.size()) throw InputError("a replicate's record in the state file is malformed");
}

std::string settings_canonical_text(const GyratorySettings& s) {
  std::string t;
  // the moulds as they are sized (simulate_replicates: the extrapolation's moulds, else
  // diameter_mm, else particles, else mould_diameter_dmax), so an unused field does not count
  const auto& ex = s.extrapolation;
  if (!ex.particles.empty()) {
    t += "moulds particles";
    for (std::size_t p : ex.particles) t += fmt::format(" {}", p);
    t += fmt::format(" -> {:a}\n", ex.target_diameter_mm);
  } else if (!ex.diameters_dmax.empty()) {
    t += "moulds dmax";
    for (double k : ex.diameters_dmax) t += fmt::format(" {:a}", k);
    t += fmt::format(" -> {:a}\n", ex.target_diameter_mm);
  } else if (s.diameter_mm > 0)
    t += fmt::format("mould diameter_mm {:a}\n", s.diameter_mm);
  else if (s.particles > 0)
    t += fmt::format("mould particles {}\n", s.particles);
  else
    t += fmt::format("mould dmax {:a}\n", s.mould_diameter_dmax);
  t += fmt::format("particle shape {} ratio {:a}\n", int(s.shape), s.shape_ratio);
  t += fmt::format("fam law {} viscosity_cP {:a} scale {:a} air_dilation {:a} fines_jamming {:a} fines_packing {:a} "
                   "roughness {:a}\n",
                   int(s.lubrication), s.viscosity_cP, s.fam_scale, s.air_dilation, s.fines_jamming_fraction,
                   s.fines_packing_ratio, s.roughness_fraction);
  // written only when on, so that the text of every run without it stays as it was
  if (s.fam_bingham_number != 0) t += fmt::format("fam bingham {:a}\n", s.fam_bingham_number);
  const bool extrapolated = effective_fam_warm_start(s) == FamWarmStart::extrapolated;
  t += fmt::format("numerics time_compression {:a} stiffness_reduction {:a} dt_fraction {:a} fam_iterations {} "
                   "fam_start {}\n",
                   s.time_compression, s.stiffness_reduction, effective_dt_fraction(s), s.fam_max_iterations,
                   extrapolated ? "extrapolated" : "previous");
  t += fmt::format("gyratory pressure_kPa {:a} tilt_deg {:a} rpm {:a} height_ratio {:a}\n", s.pressure_kPa, s.tilt_deg,
                   s.rpm, s.height_ratio);
  const auto& m = s.material;
  t += fmt::format("material {:a} {:a} {:a} {:a} {:a} {:a}\n", m.density, m.youngs, m.poisson, m.restitution,
                   m.friction, m.wall_friction);
  // a check stops or flags a run, so a record finished under other limits is not this run's
  const auto& c = s.checks;
  t += fmt::format("checks {:a} {:a} {:a} {:a} {:a} {:a}\n", c.pressure_tolerance, c.max_inertial_number,
                   c.max_mean_overlap, c.max_overlap, c.max_percent_gmm, c.max_solver_limit_fraction);
  return t;
}

std::string replicates_canonical_text(const MixDesign& mix, const GyratorySettings& s, int replicates) {
  std::string t = "dem replicates v3\n";
  for (std::size_t i = 0; i < mix.gradation.size_mm.size(); ++i)
    t += fmt::format("{:a}:{:a} ", mix.gradation.size_mm[i], mix.gradation.percent_passing[i]);
  t += fmt::format("\n{:a} {:a} {:a} {:a} {:a}\n", mix.pb_pct, mix.gsb, mix.gb, mix.gmm, mix.coarse_cut_mm);
  t += settings_canonical_text(s);
  t += fmt::format("gyrations {} seed {} replicates {}\n", s.gyrations, s.seed, replicates);
  return t;
}

std::optional<ReplicateRun> predict_replicates(const ReplicateRequest& r, tasks::Runner& runner) {
  if (r.replicates < 1) throw InputError(fmt::format("replicates {}: must be at least 1", r.replicates));
  if (r.resume && r.state_path.empty()) throw InputError("resume: needs state_path (the file to continue)");
  const auto& s = r.settings;
  const std::size_t count = std::size_t(r.replicates);
  std::vector<std::string> keys, payloads(count);
  for (std::size_t i = 0; i < count; ++i) keys.push_back(fmt::format("seed{}", s.seed + i));
  ReplicateRun run;
  std::unique_ptr<tasks::StateFile> state;
  std::vector<std::optional<tasks::Output>> done(count);
  if (!r.state_path.empty() && !runner.worker()) {
    state = std::make_unique<tasks::StateFile>(
        r.state_path, tasks::fingerprint(replicates_canonical_text(r.mix, s, r.replicates)), keys, r.resume);
    done = state->finished();
    run.from_state = state->finished_count();
  }
  const auto [jobs, per_task] = split_threads(runner, r.jobs, count - run.from_state, s.threads);
  run.jobs = jobs;
  const std::size_t per = std::max<std::size_t>(1, s.extrapolation.mould_count());
  std::mutex mu;  // serialises progress and snapshots of concurrent tasks
  std::vector<double> frac(count, 0.0);
  for (std::size_t i = 0; i < count; ++i)
    if (done[i]) frac[i] = 1;
  const bool local = runner.processes() == 1;
  const tasks::PayloadWork work = [&](std::size_t i, const std::string&) {
    auto st = s;
    st.seed = s.seed + i;
    st.threads = per_task;
    st.progress = {};
    if (s.progress && local)
      st.progress = [&, i](double f, const std::string& phase) {
        std::lock_guard<std::mutex> lock(mu);
        frac[i] = std::min(f, 1.0);
        double sum = 0;
        for (double v : frac) sum += v;
        s.progress(sum / double(count), fmt::format("{}, seed {}", phase, s.seed + i));
      };
    if (s.snapshot)  // numbered by specimen as in one run of every replicate
      st.snapshot = [&, i](const GyrationSnapshot& snap) {
        std::lock_guard<std::mutex> lock(mu);
        GyrationSnapshot c = snap;
        c.specimen = int(i * per) + snap.specimen;
        s.snapshot(c);
      };
    return simulate_one(r.mix, st);
  };
  if (runner.worker()) {
    runner.serve(work);
    return std::nullopt;
  }
  tasks::Options to;
  to.concurrent = jobs;
  to.on_finished = [&](std::size_t i, const tasks::Output& out) {
    if (state) state->append(i, out);
    ++run.ran;
    if (r.on_finished) r.on_finished(run.from_state + run.ran, count, keys[i], out.seconds);
  };
  const auto outputs = runner.run(keys, payloads, work, done, to);
  const std::size_t moulds = s.extrapolation.mould_count();
  for (const auto& out : outputs) add_replicate(out, moulds, run.summary);
  summarise_replicates(run.summary);
  return run;
}

std::optional<CalibrationResult> calibrate(const MixDesign& mix, const GyratorySettings& start,
                                           const std::vector<int>& n_meas, const std::vector<double>& meas,
                                           const CalibrationSettings& cs, tasks::Runner& runner, int jobs) {
  CalibrationTasks t;
  t.jobs = jobs;
  auto run = calibrate(mix, start, n_meas, meas, cs, runner, t);
  if (!run) return std::nullopt;
  return std::move(run->result);
}

std::optional<CalibrationRun> calibrate(const MixDesign& mix, const GyratorySettings& start, const std::vector<int>& n_meas,
                                        const std::vector<double>& meas, const CalibrationSettings& cs,
                                        tasks::Runner& runner, const CalibrationTasks& t) {
  if (!(cs.replicates >= 1)) throw InputError(fmt::format("replicates {}: must be at least 1", cs.replicates));
  if (t.resume && t.state_path.empty()) throw InputError("resume: needs state_path (the file to continue)");
  const std::size_t count = std::size_t(cs.replicates);
  const auto [at_once, per_task] = split_threads(runner, t.jobs, count, start.threads);
  // A task's payload: the evaluation's parameters, exact (%a); the rest is `start`.
  const tasks::PayloadWork work = [&](std::size_t i, const std::string& payload) {
    auto st = start;
    const char* p = payload.c_str();
    char* end = nullptr;
    for (double* x : {&st.fam_scale, &st.material.friction, &st.shape_ratio}) {
      *x = std::strtod(p, &end);
      if (end == p) throw InputError(fmt::format("calibration task {}: bad parameters '{}'", i, payload));
      p = end;
    }
    st.seed = start.seed + i;
    st.threads = per_task;
    st.progress = {};
    st.snapshot = {};
    return simulate_one(mix, st);
  };
  if (runner.worker()) {
    runner.serve(work);
    return std::nullopt;
  }
  CalibrationRun run;
  // The state file: one task per specimen of every evaluation the budget allows; opened
  // at the first evaluation, once calibrate has checked the settings.
  std::unique_ptr<tasks::StateFile> state;
  const std::size_t budget = std::size_t(std::clamp(cs.max_evaluations, 1, 10000));
  auto open_state = [&] {
    std::vector<std::string> keys;
    for (std::size_t e = 1; e <= budget; ++e)
      for (std::size_t i = 0; i < count; ++i) keys.push_back(fmt::format("eval{}/seed{}", e, start.seed + i));
    std::string text = "dem calibrate v1\n" + replicates_canonical_text(mix, start, cs.replicates);
    text += fmt::format("fit {} {} {} evaluations {} step {:a}\nmeasured", int(cs.fit_fam_scale), int(cs.fit_friction),
                        int(cs.fit_shape_ratio), cs.max_evaluations, cs.initial_step);
    for (std::size_t k = 0; k < n_meas.size() && k < meas.size(); ++k) text += fmt::format(" {}:{:a}", n_meas[k], meas[k]);
    text += fmt::format(" ({} {})\n", n_meas.size(), meas.size());
    state = std::make_unique<tasks::StateFile>(t.state_path, tasks::fingerprint(text), keys, t.resume);
  };
  std::size_t evaluation = 0;
  auto with_tasks = cs;
  with_tasks.simulate = [&](const GyratorySettings& s) {
    if (++evaluation == 1 && !t.state_path.empty()) open_state();
    const std::vector<double> params{s.fam_scale, s.material.friction, s.shape_ratio};
    std::vector<std::string> keys, payloads;
    const std::string text = fmt::format("{:a} {:a} {:a}", params[0], params[1], params[2]);
    for (std::size_t i = 0; i < count; ++i) {
      keys.push_back(fmt::format("eval{}/seed{}", evaluation, start.seed + i));
      payloads.push_back(text);
    }
    const bool stated = state && evaluation <= budget;
    const std::size_t first = (evaluation - 1) * count;  // of this evaluation's specimens in the state file
    std::vector<std::optional<tasks::Output>> done(count);
    if (stated)
      for (std::size_t i = 0; i < count; ++i) {
        const auto& rec = state->finished()[first + i];
        if (!rec) continue;
        if (rec->values.size() < 3 || !std::equal(params.begin(), params.end(), rec->values.begin()))
          throw InputError(fmt::format("{}: specimen {} was recorded with other parameters than the search's evaluation {} "
                                       "({}): the state file belongs to another search",
                                       state->path(), keys[i], evaluation, text));
        done[i] = tasks::Output{std::vector<double>(rec->values.begin() + 3, rec->values.end()), rec->seconds};
        ++run.from_state;
      }
    tasks::Options to;
    to.concurrent = at_once;
    to.on_finished = [&](std::size_t i, const tasks::Output& out) {
      ++run.ran;
      if (!stated) return;
      tasks::Output rec = out;  // the parameters first: a resumed search checks its path
      rec.values.insert(rec.values.begin(), params.begin(), params.end());
      state->append(first + i, rec);
    };
    ReplicateSummary rs;
    for (const auto& out : runner.run(keys, payloads, work, done, to))
      add_replicate(out, s.extrapolation.mould_count(), rs);
    summarise_replicates(rs);
    return rs;
  };
  run.result = calibrate(mix, start, n_meas, meas, with_tasks);
  return run;
}

}  // namespace mix::dem
