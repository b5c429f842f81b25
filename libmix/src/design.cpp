// mix::design: candidate blends, DEM tasks, Pb at the target air voids, Superpave
// criteria, ranking (issue 23). No I/O.
#include "mix/design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "mix/dem/tasks.hpp"
#include "mix/error.hpp"
#include "mix/volumetrics.hpp"

namespace mix::design {

namespace vol = mix::volumetrics;
namespace gr = mix::gradation;

namespace {

bool finite_in(double v, double lo, double hi) { return std::isfinite(v) && v > lo && v < hi; }

// % passing of g at a limit sieve: the listed (or log-interpolated) value; a sieve above
// every listed one passes 100 % (the analysis starts below it).
std::optional<double> passing_for_limit(const gr::Gradation& g, double size_mm) {
  if (!g.size_mm.empty() && size_mm > g.size_mm.front() * (1 + 1e-9)) return 100.0;
  return gr::passing_at(g, size_mm);
}

struct LimitMiss {
  double size_mm = 0;
  std::optional<double> passing;
  gr::ControlPoint limit;
};
// Limits judged on % passing to 0.1 % (AASHTO T 27 reporting precision), as M 323 checks.
std::vector<LimitMiss> limit_misses(const gr::Gradation& g, const std::vector<gr::ControlPoint>& limits) {
  std::vector<LimitMiss> out;
  for (const auto& l : limits) {
    const auto p = passing_for_limit(g, l.size_mm);
    const bool ok = p && (!l.min_pct || std::round(*p * 10) / 10 >= *l.min_pct) &&
                    (!l.max_pct || std::round(*p * 10) / 10 <= *l.max_pct);
    if (!ok) out.push_back({l.size_mm, p, l});
  }
  return out;
}

std::string limit_text(const gr::ControlPoint& l) {
  if (l.min_pct && l.max_pct) return fmt::format("{:g}-{:g} %", *l.min_pct, *l.max_pct);
  if (l.min_pct) return fmt::format(">= {:g} %", *l.min_pct);
  if (l.max_pct) return fmt::format("<= {:g} %", *l.max_pct);
  return "any";
}

// gr::combine, with the rounding noise of a proportion sum of 100 + 1 ulp clamped (a
// 100 %-passing sieve must not come out as 100.00000000000001 and be rejected).
gr::Gradation combine_clamped(const std::vector<gr::Gradation>& piles, const std::vector<double>& prop) {
  std::vector<double> scaled = prop;
  double total = 0;
  for (double v : prop) total += v;
  for (double& v : scaled) v *= 100.0 / total * (1 - 1e-15);
  auto g = gr::combine(piles, scaled, "blend");
  for (double& v : g.percent_passing) v = std::min(100.0, std::max(0.0, v));
  return g;
}

double combined_gsb(const Request& r, const std::vector<double>& p) {
  std::vector<double> g;
  for (const auto& x : r.gsb) g.push_back(*x);
  return vol::combined_specific_gravity(p, g);
}

// splitmix64 → uniform (0, 1): a portable stream (std distributions differ across libraries)
struct Sampler {
  std::uint64_t state;
  double next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return (double(z >> 11) + 0.5) * 0x1.0p-53;
  }
};

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

}  // namespace

Plan make_plan(const Request& r) {
  Plan p;
  const std::size_t n = r.stockpiles.size();
  if (n == 0) throw InputError("stockpiles: no stockpile given");
  if (r.gsb.size() != n) throw InputError(fmt::format("gsb: {} values for {} stockpiles", r.gsb.size(), n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!r.gsb[i])
      throw InputError(fmt::format("stockpile '{}': no gsb (the bulk specific gravity of every stockpile is needed for "
                                   "the VMA: a gsb column)",
                                   r.stockpiles[i].name));
    if (!finite_in(*r.gsb[i], 1.0, 5.0))
      throw InputError(fmt::format("stockpile '{}': gsb {} is not a specific gravity in (1, 5)", r.stockpiles[i].name, *r.gsb[i]));
  }
  if (!r.bounds.empty() && r.bounds.size() != n)
    throw InputError(fmt::format("bounds: {} for {} stockpiles", r.bounds.size(), n));
  if (!finite_in(r.gb, 0.8, 1.5)) throw InputError(fmt::format("gb: {} is not a binder specific gravity in (0.8, 1.5)", r.gb));
  if (r.pb_levels_pct.size() < 2) throw InputError("pb_levels_pct: give at least two binder contents (a range or levels)");
  p.pb_levels_pct = r.pb_levels_pct;
  std::sort(p.pb_levels_pct.begin(), p.pb_levels_pct.end());
  for (std::size_t i = 0; i < p.pb_levels_pct.size(); ++i) {
    if (!finite_in(p.pb_levels_pct[i], 0.0, 20.0))
      throw InputError(fmt::format("pb_levels_pct: {} is not a binder content in (0, 20) %", p.pb_levels_pct[i]));
    if (i > 0 && p.pb_levels_pct[i] - p.pb_levels_pct[i - 1] < 1e-6)
      throw InputError(fmt::format("pb_levels_pct: {} % is given twice", p.pb_levels_pct[i]));
  }
  if (r.gse) {
    p.gse = *r.gse;
  } else if (r.measured_gmm && r.measured_pb_pct) {
    if (!finite_in(*r.measured_gmm, 1.0, 5.0)) throw InputError(fmt::format("measured_gmm: {} is not a Gmm in (1, 5)", *r.measured_gmm));
    if (!finite_in(*r.measured_pb_pct, 0.0, 20.0))
      throw InputError(fmt::format("measured_pb_pct: {} is not a binder content in (0, 20) %", *r.measured_pb_pct));
    p.gse = vol::effective_specific_gravity(*r.measured_gmm, *r.measured_pb_pct, r.gb);  // AASHTO R 35
  } else {
    throw InputError("gse: give the effective specific gravity of the aggregate, or one measured Gmm with its Pb");
  }
  if (!finite_in(p.gse, 1.0, 5.0)) throw InputError(fmt::format("gse: {} is not a specific gravity in (1, 5)", p.gse));
  p.levels = compaction::criteria_levels(r.levels);
  if (p.levels.ninitial < 1 || p.levels.ndesign < 1 || p.levels.nmax < 1)
    throw InputError("levels: the design needs Ninitial, Ndesign and Nmax (the table has no Ninitial: give it)");
  if (!r.nmas_mm) throw InputError("nmas_mm: give the nominal maximum aggregate size (VMA, VFA and DP limits depend on it)");
  p.nmas_mm = *r.nmas_mm;
  (void)vol::vma_minimum(p.nmas_mm);  // InputError for an NMAS M 323 does not list
  p.limits = r.limits.empty() ? gr::control_points(p.nmas_mm) : r.limits;
  if (!finite_in(r.target_va_pct, 0.0, 50.0))
    throw InputError(fmt::format("target_va_pct: {} is not an air-void content in (0, 50) %", r.target_va_pct));
  if (r.candidates < 1 || r.candidates > 200) throw InputError(fmt::format("candidates: {} is not 1..200", r.candidates));
  if (r.specimens < 1 || r.specimens > 100) throw InputError(fmt::format("specimens: {} is not 1..100", r.specimens));
  return p;
}

const char* side_of_mdl(const Candidate& c) { return c.mdl_deviation_pct < 0 ? "coarse" : "fine"; }

double mdl_deviation(const gr::Gradation& g) {
  const double dmax = gr::maximum_size(g);
  double s = 0;
  int k = 0;
  for (std::size_t i = 0; i < g.size_mm.size(); ++i)
    if (g.size_mm[i] < dmax * (1 - 1e-9)) {
      s += g.percent_passing[i] - gr::max_density_passing(g.size_mm[i], dmax);  // FHWA 0.45-power line
      ++k;
    }
  return k ? s / k : 0.0;
}

std::vector<Candidate> generate_candidates(const Request& r, const Plan& p) {
  const std::size_t n = r.stockpiles.size();
  std::vector<blend::Bounds> bounds = r.bounds.empty() ? std::vector<blend::Bounds>(n) : r.bounds;
  double lsum = 0, usum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& b = bounds[i];
    if (!(b.lower_pct >= 0 && b.upper_pct <= 100 && b.lower_pct <= b.upper_pct))
      throw InputError(fmt::format("bounds of '{}': {}-{} % is not a range within 0-100 %", r.stockpiles[i].name,
                                   b.lower_pct, b.upper_pct));
    lsum += b.lower_pct;
    usum += b.upper_pct;
  }
  if (lsum > 100 + 1e-9 || usum < 100 - 1e-9)
    throw InputError(fmt::format("bounds: the lower bounds sum to {:g} % and the upper to {:g} %: no blend sums to 100 %", lsum, usum));
  for (const auto& l : p.limits)
    for (const auto& s : r.stockpiles)
      if (!passing_for_limit(s, l.size_mm))
        throw InputError(fmt::format("stockpile '{}': no % passing at the {:g} mm sieve of the gradation limits", s.name, l.size_mm));

  std::vector<blend::Target> targets;
  for (const auto& l : p.limits) {
    blend::Target t;
    t.size_mm = l.size_mm;
    t.low_pct = l.min_pct.value_or(0.0);
    t.high_pct = l.max_pct.value_or(100.0);
    t.two_sided = l.min_pct && l.max_pct && *l.min_pct < *l.max_pct;
    targets.push_back(t);
  }
  // the optimiser needs every target sieve listed: limits above the top sieve pass 100 %
  std::vector<gr::Gradation> piles = r.stockpiles;
  for (auto& s : piles)
    for (const auto& l : p.limits)
      if (l.size_mm > s.size_mm.front() * (1 + 1e-9)) {
        s.size_mm.insert(s.size_mm.begin(), l.size_mm);
        s.percent_passing.insert(s.percent_passing.begin(), 100.0);
      }
  auto make = [&](const std::vector<double>& prop, const std::string& origin) {
    Candidate c;
    c.origin = origin;
    c.proportions_pct = prop;
    c.combined = combine_clamped(r.stockpiles, prop);
    c.gsb = combined_gsb(r, prop);
    c.mdl_deviation_pct = mdl_deviation(c.combined);
    try {
      c.bailey = gr::bailey_ratios(c.combined);
    } catch (const Error&) {
    }
    c.p0075_pct = gr::passing_at(c.combined, 0.075);
    return c;
  };
  const auto best = blend::optimise(piles, targets, bounds);
  std::vector<Candidate> out{make(best.proportions_pct, "optimised")};
  const auto miss = limit_misses(out[0].combined, p.limits);
  if (!miss.empty()) {
    std::string props;
    for (std::size_t i = 0; i < n; ++i)
      props += fmt::format("{}{} {:.1f} %", i ? ", " : "", r.stockpiles[i].name, best.proportions_pct[i]);
    const auto& m = miss.front();
    throw InputError(fmt::format(
        "no blend within the bounds meets the gradation limits: the closest ({}) passes {} on the {:g} mm sieve "
        "against {}{}",
        props, m.passing ? fmt::format("{:.1f} %", *m.passing) : std::string("nothing"), m.size_mm, limit_text(m.limit),
        miss.size() > 1 ? fmt::format(" ({} more sieves miss)", miss.size() - 1) : std::string()));
  }
  if (r.candidates == 1 || n == 1) {
    out[0].name = "C1";
    return out;
  }
  // A seeded sample of the bounded simplex (uniform: flat Dirichlet over the free 100 - sum
  // of the lower bounds, rejecting draws above an upper bound), kept where feasible.
  Sampler rng{r.sample_seed};
  std::vector<Candidate> pool;
  const int want = 3000, max_draws = 200000;
  for (int d = 0; d < max_draws && int(pool.size()) < want; ++d) {
    std::vector<double> e(n);
    double es = 0;
    for (auto& v : e) es += (v = -std::log(rng.next()));
    std::vector<double> prop(n);
    bool ok = true;
    for (std::size_t i = 0; i < n; ++i) {
      prop[i] = bounds[i].lower_pct + (100 - lsum) * e[i] / es;
      ok = ok && prop[i] <= bounds[i].upper_pct;
    }
    if (!ok) continue;
    Candidate c = make(prop, "space-filling");
    if (limit_misses(c.combined, p.limits).empty()) pool.push_back(std::move(c));
  }
  auto take = [&](std::size_t k, const char* origin) {
    pool[k].origin = origin;
    out.push_back(std::move(pool[k]));
    pool.erase(pool.begin() + long(k));
  };
  auto too_close = [&](const Candidate& c) {
    for (const auto& o : out)
      if (distance(o.proportions_pct, c.proportions_pct) < 0.5) return true;
    return false;
  };
  pool.erase(std::remove_if(pool.begin(), pool.end(), too_close), pool.end());
  if (!pool.empty() && int(out.size()) < r.candidates) {
    auto k = std::min_element(pool.begin(), pool.end(), [](const Candidate& a, const Candidate& b) {
      return a.mdl_deviation_pct < b.mdl_deviation_pct;
    });
    take(std::size_t(k - pool.begin()), "coarsest");
  }
  pool.erase(std::remove_if(pool.begin(), pool.end(), too_close), pool.end());
  if (!pool.empty() && int(out.size()) < r.candidates) {
    auto k = std::max_element(pool.begin(), pool.end(), [](const Candidate& a, const Candidate& b) {
      return a.mdl_deviation_pct < b.mdl_deviation_pct;
    });
    take(std::size_t(k - pool.begin()), "finest");
  }
  // maximin: the feasible blend furthest (in proportions) from those chosen
  while (int(out.size()) < r.candidates) {
    pool.erase(std::remove_if(pool.begin(), pool.end(), too_close), pool.end());
    if (pool.empty()) break;
    std::size_t bi = 0;
    double bd = -1;
    for (std::size_t k = 0; k < pool.size(); ++k) {
      double dmin = std::numeric_limits<double>::infinity();
      for (const auto& o : out) dmin = std::min(dmin, distance(o.proportions_pct, pool[k].proportions_pct));
      if (dmin > bd) bd = dmin, bi = k;
    }
    take(bi, "space-filling");
  }
  for (std::size_t i = 0; i < out.size(); ++i) out[i].name = fmt::format("C{}", i + 1);
  return out;
}

dem::MixDesign dem_mix(const Request& r, const Plan& p, const Candidate& c, double pb_pct) {
  dem::MixDesign m;
  m.gradation = c.combined;
  m.pb_pct = pb_pct;
  m.gsb = c.gsb;
  m.gb = r.gb;
  m.gmm = vol::max_specific_gravity(p.gse, pb_pct, r.gb);  // AASHTO R 35, Gse held
  m.coarse_cut_mm = r.coarse_cut_mm;
  return m;
}

namespace {
dem::GyratorySettings task_settings(const Request& r, const Plan& p, int specimen) {
  dem::GyratorySettings s = r.dem;
  s.gyrations = p.levels.nmax;
  s.seed = r.seed + std::uint64_t(specimen);
  s.progress = nullptr;
  s.snapshot = nullptr;
  return s;
}
}  // namespace

std::vector<Task> plan_tasks(const Request& r, const Plan& p, const std::vector<Candidate>& c) {
  std::vector<Task> t;
  for (std::size_t ci = 0; ci < c.size(); ++ci)
    for (std::size_t l = 0; l < p.pb_levels_pct.size(); ++l) {
      const auto mix = dem_mix(r, p, c[ci], p.pb_levels_pct[l]);
      if (c[ci].gsb > p.gse + 1e-9)
        throw InputError(fmt::format("gse: {:.3f} is below the bulk gravity {:.3f} of candidate {} (negative absorption)",
                                     p.gse, c[ci].gsb, c[ci].name));
      dem::validate_settings(mix, task_settings(r, p, 0));
      for (int s = 0; s < r.specimens; ++s)
        t.push_back({ci, l, s, fmt::format("{}/pb{:g}/s{}", c[ci].name, p.pb_levels_pct[l], r.seed + std::uint64_t(s))});
    }
  return t;
}

tasks::Output run_task(const Request& r, const Plan& p, const std::vector<Candidate>& c, const Task& t) {
  const auto mix = dem_mix(r, p, c.at(t.candidate), p.pb_levels_pct.at(t.level));
  const auto s = task_settings(r, p, t.specimen);
  dem::GyratoryResult g;
  if (s.extrapolation.mould_count() == 0) {
    g = dem::simulate_gyratory(mix, s);
  } else {
    g = dem::simulate_replicates(mix, s, 1).runs.at(0);
  }
  tasks::Output o;
  o.values = g.percent_gmm;
  o.seconds = g.wall_seconds;
  return o;
}

std::string canonical_text(const Request& r, const Plan& p, const std::vector<Candidate>& c) {
  std::string s = "design v2\n";
  for (const auto& k : c) {
    s += k.name;
    for (double v : k.proportions_pct) s += fmt::format(" {:a}", v);
    for (std::size_t i = 0; i < k.combined.size_mm.size(); ++i)
      s += fmt::format(" {:a}:{:a}", k.combined.size_mm[i], k.combined.percent_passing[i]);
    s += fmt::format(" gsb {:a}\n", k.gsb);
  }
  s += fmt::format("gb {:a} gse {:a} cut {:a} levels {} {} {} seed {} specimens {}\npb", r.gb, p.gse, r.coarse_cut_mm,
                   p.levels.ninitial, p.levels.ndesign, p.levels.nmax, r.seed, r.specimens);
  for (double v : p.pb_levels_pct) s += fmt::format(" {:a}", v);
  s += "\n" + dem::settings_canonical_text(r.dem);
  return s;
}

std::optional<Crossing> interpolate_crossing(const std::vector<double>& x, const std::vector<double>& y, double target) {
  if (x.size() != y.size()) throw InputError("interpolate_crossing: x and y differ in length");
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double a = y[i] - target, b = y[i + 1] - target;
    if (a == 0) return Crossing{x[i], i, 0.0};
    if ((a < 0) != (b < 0) || b == 0) {
      const double w = a / (a - b);
      return Crossing{x[i] + w * (x[i + 1] - x[i]), i, w};
    }
  }
  return std::nullopt;
}

double traffic_of(const compaction::CriteriaOptions& o) { return o.traffic_esals_million.value_or(10.0); }

std::vector<Check> check_optimum(const Optimum& o, double nmas_mm, const compaction::Criteria& levels,
                                 double traffic_million_esals) {
  std::vector<Check> c;
  auto add = [&](std::string name, double v, std::optional<double> lo, std::optional<double> hi) {
    c.push_back({std::move(name), v, lo, hi, (!lo || v >= *lo) && (!hi || v <= *hi)});
  };
  add("VMA %", o.vma_pct, vol::vma_minimum(nmas_mm), std::nullopt);                   // M 323 Table 6
  const auto vfa = vol::vfa_range(traffic_million_esals, nmas_mm);
  add("VFA %", o.vfa_pct, vfa.first, vfa.second);
  if (o.dust_proportion) {
    const auto dp = vol::dust_proportion_range(nmas_mm);
    add("Dust proportion", *o.dust_proportion, dp.first, dp.second);
  }
  if (std::isfinite(levels.level.max_gmm_ninitial)) add("%Gmm at Ninitial", o.gmm_ninitial, std::nullopt, levels.level.max_gmm_ninitial);
  if (std::isfinite(levels.level.max_gmm_nmax)) add("%Gmm at Nmax", o.gmm_nmax, std::nullopt, levels.level.max_gmm_nmax);
  return c;
}

Result evaluate(const Request& r, const Plan& p, const std::vector<Candidate>& c, const std::vector<Task>& t,
                const std::vector<tasks::Output>& outputs) {
  if (outputs.size() != t.size()) throw InputError(fmt::format("evaluate: {} outputs for {} tasks", outputs.size(), t.size()));
  const std::size_t nl = p.pb_levels_pct.size();
  const auto nmax = std::size_t(p.levels.nmax);
  // curves[candidate][level] = specimen curves
  std::vector<std::vector<std::vector<const std::vector<double>*>>> curves(c.size(), std::vector<std::vector<const std::vector<double>*>>(nl));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (outputs[i].values.size() != nmax)
      throw NumericalError(fmt::format("task {}: {} gyrations simulated, {} expected", t[i].key, outputs[i].values.size(), nmax));
    curves.at(t[i].candidate).at(t[i].level).push_back(&outputs[i].values);
  }
  Result res;
  res.plan = p;
  res.tasks = t.size();
  const double traffic = traffic_of(r.levels);
  for (std::size_t ci = 0; ci < c.size(); ++ci) {
    CandidateResult cr;
    cr.candidate = c[ci];
    std::vector<double> pb, va, vma, nini, nmx;
    for (std::size_t l = 0; l < nl; ++l) {
      const auto& spec = curves[ci][l];
      if (spec.empty()) throw InputError(fmt::format("evaluate: no specimen of {} at Pb {}", c[ci].name, p.pb_levels_pct[l]));
      Level lv;
      lv.pb_pct = p.pb_levels_pct[l];
      lv.gmm = vol::max_specific_gravity(p.gse, lv.pb_pct, r.gb);
      lv.curve.assign(nmax, 0.0);
      std::vector<double> vas;
      for (const auto* s : spec) {
        for (std::size_t n = 0; n < nmax; ++n) lv.curve[n] += (*s)[n] / double(spec.size());
        vas.push_back(100.0 - (*s)[std::size_t(p.levels.ndesign) - 1]);
      }
      lv.gmm_ninitial = lv.curve[std::size_t(p.levels.ninitial) - 1];
      lv.gmm_ndesign = lv.curve[std::size_t(p.levels.ndesign) - 1];
      lv.gmm_nmax = lv.curve[nmax - 1];
      lv.va_pct = 100.0 - lv.gmm_ndesign;  // Va = 100 - %Gmm at Ndesign
      if (vas.size() >= 2) {
        double ss = 0;
        for (double v : vas) ss += (v - lv.va_pct) * (v - lv.va_pct);
        lv.va_sd = std::sqrt(ss / double(vas.size() - 1));
      }
      const double gmb = lv.gmm_ndesign / 100.0 * lv.gmm;
      lv.vma_pct = vol::vma(gmb, c[ci].gsb, vol::aggregate_content(lv.pb_pct));  // VMA = 100 - Gmb Ps/Gsb
      pb.push_back(lv.pb_pct);
      va.push_back(lv.va_pct);
      vma.push_back(lv.vma_pct);
      nini.push_back(lv.gmm_ninitial);
      nmx.push_back(lv.gmm_nmax);
      cr.levels.push_back(std::move(lv));
    }
    const auto x = interpolate_crossing(pb, va, r.target_va_pct);
    if (!x) {
      const auto [lo, hi] = std::minmax_element(va.begin(), va.end());
      cr.note = fmt::format("Va {:.2f}-{:.2f} % at Ndesign over Pb {:g}-{:g} %: the target {:g} % is not reached (no extrapolation)",
                            *lo, *hi, pb.front(), pb.back(), r.target_va_pct);
    } else {
      Optimum o;
      const std::size_t a = x->lower, b = std::min(a + 1, nl - 1);
      const double w = x->weight;
      auto lerp = [&](const std::vector<double>& v) { return v[a] + w * (v[b] - v[a]); };
      o.pb_pct = x->x;
      o.gmm = vol::max_specific_gravity(p.gse, o.pb_pct, r.gb);
      o.vma_pct = lerp(vma);
      o.vfa_pct = vol::vfa(o.vma_pct, r.target_va_pct);
      const double ps = vol::aggregate_content(o.pb_pct);
      o.pbe_pct = vol::effective_binder(o.pb_pct, vol::absorbed_binder(p.gse, c[ci].gsb, r.gb), ps);
      if (c[ci].p0075_pct) o.dust_proportion = vol::dust_proportion(*c[ci].p0075_pct, o.pbe_pct);
      o.gmm_ninitial = lerp(nini);
      o.gmm_nmax = lerp(nmx);
      const auto& la = cr.levels[a];
      const auto& lb = cr.levels[b];
      if (la.va_sd && lb.va_sd && b != a) {
        const double slope = (lb.va_pct - la.va_pct) / (lb.pb_pct - la.pb_pct);
        const double sd_mean = ((1 - w) * *la.va_sd + w * *lb.va_sd) / std::sqrt(double(r.specimens));
        if (slope != 0) o.pb_se = sd_mean / std::abs(slope);
      }
      o.checks = check_optimum(o, p.nmas_mm, p.levels, traffic);
      o.passes = std::all_of(o.checks.begin(), o.checks.end(), [](const Check& k) { return k.pass; });
      cr.optimum = o;
    }
    res.candidates.push_back(std::move(cr));
  }
  if (std::none_of(res.candidates.begin(), res.candidates.end(), [](const CandidateResult& k) { return k.optimum.has_value(); })) {
    double lo = 1e300, hi = -1e300;
    for (const auto& k : res.candidates)
      for (const auto& l : k.levels) lo = std::min(lo, l.va_pct), hi = std::max(hi, l.va_pct);
    throw InputError(fmt::format("pb_levels_pct: over Pb {:g}-{:g} % no candidate reaches {:g} % air voids at Ndesign "
                                 "(predicted Va {:.2f}-{:.2f} %); widen the Pb range (no Pb is extrapolated)",
                                 p.pb_levels_pct.front(), p.pb_levels_pct.back(), r.target_va_pct, lo, hi));
  }
  rank(res.candidates);
  return res;
}

void rank(std::vector<CandidateResult>& c) {
  auto failures = [](const CandidateResult& k) {
    return k.optimum ? std::count_if(k.optimum->checks.begin(), k.optimum->checks.end(), [](const Check& x) { return !x.pass; })
                     : 1000;
  };
  std::stable_sort(c.begin(), c.end(), [&](const CandidateResult& a, const CandidateResult& b) {
    if (a.optimum.has_value() != b.optimum.has_value()) return a.optimum.has_value();
    if (!a.optimum) return false;
    const auto fa = failures(a), fb = failures(b);
    if (fa != fb) return fa < fb;
    return a.optimum->pb_pct < b.optimum->pb_pct;
  });
  for (std::size_t i = 0; i < c.size(); ++i) {
    c[i].rank = int(i + 1);
    c[i].tied_with.clear();
  }
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = 0; j < c.size(); ++j) {
      if (i == j || !c[i].optimum || !c[j].optimum || !c[i].optimum->pb_se || !c[j].optimum->pb_se) continue;
      const double se = std::hypot(*c[i].optimum->pb_se, *c[j].optimum->pb_se);
      if (std::abs(c[i].optimum->pb_pct - c[j].optimum->pb_pct) < 2 * se) c[i].tied_with.push_back(c[j].candidate.name);
    }
}

Result run(const Request& r, const tasks::Options& options) {
  const Plan p = make_plan(r);
  const auto c = generate_candidates(r, p);
  const auto t = plan_tasks(r, p, c);
  const auto out = tasks::run_local(t.size(), [&](std::size_t i) { return run_task(r, p, c, t[i]); }, {}, options);
  return evaluate(r, p, c, t, out);
}

}  // namespace mix::design
