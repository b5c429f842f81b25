#include "mix/volumetrics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numeric>

#include "mix/error.hpp"

namespace mix::volumetrics {

double aggregate_content(double pb_pct) { return 100.0 - pb_pct; }

double effective_specific_gravity(double gmm, double pb_pct, double gb) {
  return (100.0 - pb_pct) / (100.0 / gmm - pb_pct / gb);
}

double max_specific_gravity(double gse, double pb_pct, double gb) {
  return 100.0 / ((100.0 - pb_pct) / gse + pb_pct / gb);
}

double absorbed_binder(double gse, double gsb, double gb) { return 100.0 * gb * (gse - gsb) / (gsb * gse); }

double effective_binder(double pb_pct, double pba_pct, double ps_pct) { return pb_pct - pba_pct * ps_pct / 100.0; }

double air_voids(double gmm, double gmb) { return 100.0 * (gmm - gmb) / gmm; }

double vma(double gmb, double gsb, double ps_pct) { return 100.0 - gmb * ps_pct / gsb; }

double vfa(double vma_pct, double va_pct) { return 100.0 * (vma_pct - va_pct) / vma_pct; }

double percent_gmm(double gmb, double gmm) { return 100.0 * gmb / gmm; }

double dust_proportion(double p0075_pct, double pbe_pct) { return p0075_pct / pbe_pct; }

double combined_specific_gravity(const std::vector<double>& proportions_pct, const std::vector<double>& gravities) {
  if (proportions_pct.size() != gravities.size() || proportions_pct.empty())
    throw InputError(fmt::format("combined specific gravity: {} proportions for {} gravities",
                                 proportions_pct.size(), gravities.size()));
  double mass = 0.0, volume = 0.0;
  for (std::size_t i = 0; i < gravities.size(); ++i) {
    if (!(gravities[i] >= 1.0 && gravities[i] <= 4.0))
      throw InputError(fmt::format("combined specific gravity: gravity {} of component {} is outside 1-4",
                                   gravities[i], i + 1));
    if (!(proportions_pct[i] >= 0.0))
      throw InputError(fmt::format("combined specific gravity: proportion {} of component {} is negative",
                                   proportions_pct[i], i + 1));
    mass += proportions_pct[i];
    volume += proportions_pct[i] / gravities[i];
  }
  if (!(mass > 0.0)) throw InputError("combined specific gravity: the proportions sum to zero");
  return mass / volume;
}

const char* origin_name(Origin o) {
  switch (o) {
    case Origin::missing: return "missing";
    case Origin::input: return "input";
    case Origin::computed: return "computed";
    case Origin::given: return "given";
  }
  return "missing";
}

namespace {

std::string label(const SpecimenInput& in) { return in.name.empty() ? std::string("(unnamed)") : in.name; }

void check_gravity(std::vector<InputProblem>& out, const std::optional<double>& g, const char* field,
                   const char* what, double lo, double hi) {
  if (!g) return;
  if (auto problem = gravity_problem(*g, field, what, lo, hi)) out.push_back({field, *problem});
}

void check_percent(std::vector<InputProblem>& out, const std::optional<double>& p, const char* field,
                   const char* what) {
  if (!p) return;
  if (!std::isfinite(*p) || *p < 0.0 || *p > 100.0)
    out.push_back({field, fmt::format("{} {} is outside 0-100 % ({})", field, *p, what)});
}

Quantity in_q(const std::optional<double>& v) { return v ? Quantity{*v, Origin::input} : Quantity{}; }
Quantity computed(double v) { return Quantity{v, Origin::computed}; }

}  // namespace

std::optional<std::string> gravity_problem(double g, const std::string& field, const std::string& what, double lo,
                                           double hi) {
  if (std::isfinite(g) && g >= lo && g <= hi) return std::nullopt;
  return fmt::format("{} {} is outside {}-{}; it cannot be a specific gravity of {}", field, g, lo, hi, what);
}

std::vector<InputProblem> check_inputs(const SpecimenInput& in, const Tolerances& tol) {
  std::vector<InputProblem> out;
  check_gravity(out, in.gmm, "gmm", "a mixture", gravity_min, gravity_max);
  check_gravity(out, in.gmb, "gmb", "a mixture", gravity_min, gravity_max);
  check_gravity(out, in.gsb, "gsb", "an aggregate", gravity_min, gravity_max);
  check_gravity(out, in.gse, "gse", "an aggregate", gravity_min, gravity_max);
  // Paving binders are 1.00-1.05; allow a margin either side.
  check_gravity(out, in.gb, "gb", "an asphalt binder", binder_gravity_min, binder_gravity_max);
  if (in.pb_pct && (!std::isfinite(*in.pb_pct) || *in.pb_pct < 0.0 || *in.pb_pct >= 100.0))
    out.push_back({"pb_pct", fmt::format("pb_pct {} is outside 0-100 % (binder content of the mix)", *in.pb_pct)});
  check_percent(out, in.p0075_pct, "p0075_pct", "aggregate passing 0.075 mm");
  check_percent(out, in.ps_pct, "ps_pct", "aggregate content of the mix");
  check_percent(out, in.pba_pct, "pba_pct", "absorbed binder");
  check_percent(out, in.pbe_pct, "pbe_pct", "effective binder");
  check_percent(out, in.va_pct, "vtm_pct", "air voids");
  check_percent(out, in.vma_pct, "vma_pct", "voids in mineral aggregate");
  check_percent(out, in.vfa_pct, "vfa_pct", "voids filled with asphalt");
  if (!out.empty()) return out;  // the relational checks need sane numbers
  // VMA = Va + Vbe (AASHTO R 35): the air voids, given or from Gmm and Gmb, lie inside the VMA.
  std::optional<double> va = in.va_pct;
  if (!va && in.gmm && in.gmb) va = air_voids(*in.gmm, *in.gmb);
  if (in.vma_pct && va && !(*va < *in.vma_pct))
    out.push_back({"vma_pct", fmt::format("vma_pct {} is not above the air voids {:.2f} %: the voids in the mineral "
                                          "aggregate hold the air voids and the effective binder",
                                          *in.vma_pct, *va)});
  if (in.gmm && in.gmb && *in.gmb > *in.gmm)
    out.push_back({"gmb", fmt::format("Gmb {} exceeds Gmm {}: a compacted specimen cannot be denser than its "
                                      "voidless mixture",
                                      *in.gmb, *in.gmm)});
  if (in.gsb) {
    std::optional<double> gse = in.gse;
    std::string field = "gse";
    if (!gse && in.gmm && in.pb_pct && in.gb) {
      gse = effective_specific_gravity(*in.gmm, *in.pb_pct, *in.gb);
      field = "gmm";
    }
    if (gse && *gse < *in.gsb - tol.gse_below_gsb)
      out.push_back({field, fmt::format("Gse {:.4f}{} is below Gsb {} by more than {}: the aggregate would absorb a "
                                        "negative amount of binder",
                                        *gse, field == "gmm" ? " (from Gmm, Pb, Gb)" : "", *in.gsb,
                                        tol.gse_below_gsb)});
  }
  return out;
}

Volumetrics analyse(const SpecimenInput& in, const Tolerances& tol) {
  const auto problems = check_inputs(in, tol);
  if (!problems.empty())
    throw InputError(fmt::format("specimen '{}': field '{}': {}", label(in), problems.front().field,
                                 problems.front().message));
  Volumetrics v;
  v.name = in.name;
  v.gmm = in_q(in.gmm);
  v.gmb = in_q(in.gmb);
  v.gb = in_q(in.gb);
  v.pb_pct = in_q(in.pb_pct);
  v.gsb = in_q(in.gsb);
  v.p0075_pct = in_q(in.p0075_pct);

  auto compare = [&](const std::optional<double>& given, const Quantity& q, const char* field, double t,
                     const std::string& basis) {
    if (given && q.origin == Origin::computed && std::abs(*given - q.value) > t)
      v.discrepancies.push_back({field, *given, q.value, basis});
  };
  auto fill = [](Quantity& q, const std::optional<double>& given) {
    if (!q.known() && given) q = Quantity{*given, Origin::given};
  };

  if (v.pb_pct.known()) {
    v.ps_pct = computed(aggregate_content(v.pb_pct.value));
  } else if (in.ps_pct) {
    v.ps_pct = Quantity{*in.ps_pct, Origin::given};
    v.pb_pct = computed(100.0 - *in.ps_pct);
  }
  compare(in.ps_pct, v.ps_pct, "ps_pct", tol.percent, "100 - Pb");

  const bool gse_computable = v.gmm.known() && v.pb_pct.known() && v.gb.known();
  if (gse_computable) v.gse_from_gmm = effective_specific_gravity(v.gmm.value, v.pb_pct.value, v.gb.value);
  if (in.gse && in.gse_from_gmm_first && v.gse_from_gmm) {
    v.gse = computed(*v.gse_from_gmm);
    if (std::abs(*v.gse_from_gmm - *in.gse) > tol.gravity)
      v.discrepancies.push_back({"gse", *in.gse, *v.gse_from_gmm, "Gmm, Pb, Gb"});
  } else if (in.gse) {
    v.gse = Quantity{*in.gse, Origin::input};
    if (v.gse_from_gmm && std::abs(*v.gse_from_gmm - *in.gse) > tol.gravity)
      v.discrepancies.push_back({"gse", *in.gse, *v.gse_from_gmm, "Gmm, Pb, Gb"});
  } else if (v.gse_from_gmm) {
    v.gse = computed(*v.gse_from_gmm);
  }

  if (v.gse.known() && v.gsb.known() && v.gb.known())
    v.pba_pct = computed(absorbed_binder(v.gse.value, v.gsb.value, v.gb.value));
  compare(in.pba_pct, v.pba_pct, "pba_pct", tol.percent, "Gse, Gsb, Gb");
  fill(v.pba_pct, in.pba_pct);

  if (v.pb_pct.known() && v.pba_pct.known() && v.ps_pct.known())
    v.pbe_pct = computed(effective_binder(v.pb_pct.value, v.pba_pct.value, v.ps_pct.value));
  compare(in.pbe_pct, v.pbe_pct, "pbe_pct", tol.percent, "Pb - Pba Ps/100");
  fill(v.pbe_pct, in.pbe_pct);

  if (v.gmm.known() && v.gmb.known()) {
    v.va_pct = computed(air_voids(v.gmm.value, v.gmb.value));
    v.percent_gmm = computed(percent_gmm(v.gmb.value, v.gmm.value));
  }
  compare(in.va_pct, v.va_pct, "vtm_pct", tol.percent, "Gmm, Gmb");
  fill(v.va_pct, in.va_pct);
  if (!v.percent_gmm.known() && v.va_pct.known()) v.percent_gmm = computed(100.0 - v.va_pct.value);

  if (v.gmb.known() && v.gsb.known() && v.ps_pct.known())
    v.vma_pct = computed(vma(v.gmb.value, v.gsb.value, v.ps_pct.value));
  compare(in.vma_pct, v.vma_pct, "vma_pct", tol.percent, "Gmb, Gsb, Ps");
  fill(v.vma_pct, in.vma_pct);

  if (v.vma_pct.known() && v.va_pct.known() && v.vma_pct.value > 0.0)
    v.vfa_pct = computed(vfa(v.vma_pct.value, v.va_pct.value));
  compare(in.vfa_pct, v.vfa_pct, "vfa_pct", tol.vfa, "VMA, Va");
  fill(v.vfa_pct, in.vfa_pct);

  if (v.p0075_pct.known() && v.pbe_pct.known() && v.pbe_pct.value > 0.0)
    v.dust_proportion = computed(dust_proportion(v.p0075_pct.value, v.pbe_pct.value));
  return v;
}

Estimate estimate_at_air_voids(const Trial& t, double target_va_pct) {
  if (!(target_va_pct > 0.0 && target_va_pct < 20.0))
    throw InputError(fmt::format("target air voids {} % is outside 0-20 %", target_va_pct));
  if (!(t.pb_pct > 0.0 && t.pb_pct < 100.0))
    throw InputError(fmt::format("trial binder content {} % is outside 0-100 %", t.pb_pct));
  if (!(t.vma_pct > 0.0 && t.vma_pct < 100.0) || !(t.va_pct >= 0.0 && t.va_pct < t.vma_pct))
    throw InputError(fmt::format("trial VMA {} % and air voids {} % are not a physical pair", t.vma_pct, t.va_pct));
  Estimate e;
  e.target_va_pct = target_va_pct;
  // MS-2 / SP-2: 0.4 % binder per 1 % air voids.
  e.pb_pct = t.pb_pct + 0.4 * (t.va_pct - target_va_pct);
  // MS-2 / SP-2: C = 0.1 below the target air voids, 0.2 at or above it.
  const double c = t.va_pct < target_va_pct ? 0.1 : 0.2;
  e.vma_pct = t.vma_pct + c * (target_va_pct - t.va_pct);
  e.vfa_pct = vfa(e.vma_pct, target_va_pct);
  if (t.gb && t.gse && t.gsb) {
    const double ps = aggregate_content(e.pb_pct);
    e.pbe_pct = effective_binder(e.pb_pct, absorbed_binder(*t.gse, *t.gsb, *t.gb), ps);
    if (t.p0075_pct && *e.pbe_pct > 0.0) e.dust_proportion = dust_proportion(*t.p0075_pct, *e.pbe_pct);
  }
  if (t.percent_gmm_nini) e.percent_gmm_nini = *t.percent_gmm_nini - (target_va_pct - t.va_pct);
  return e;
}

RegressedDesign regressed_air_voids(double pb_pct, double gmm, double gmb, double gb, double target_va_pct,
                                    std::optional<double> gsb) {
  SpecimenInput in;
  in.name = "design";
  in.pb_pct = pb_pct;
  in.gmm = gmm;
  in.gmb = gmb;
  in.gb = gb;
  in.gsb = gsb;
  const auto problems = check_inputs(in);
  if (!problems.empty())
    throw InputError(fmt::format("regressed air voids: field '{}': {}", problems.front().field,
                                 problems.front().message));
  const double va = air_voids(gmm, gmb);
  if (!(target_va_pct >= 0.0 && target_va_pct <= va))
    throw InputError(fmt::format("regressed air voids: the target {} % must lie between 0 and the design's {:.2f} %",
                                 target_va_pct, va));
  const double gse = effective_specific_gravity(gmm, pb_pct, gb);
  const double d_va = va - target_va_pct;
  // Per unit bulk volume: binder mass Gmb Pb/100 plus Gb dVa/100 of new binder.
  RegressedDesign r;
  r.gmb = gmb + gb * d_va / 100.0;
  r.pb_pct = 100.0 * (gmb * pb_pct / 100.0 + gb * d_va / 100.0) / r.gmb;
  r.added_binder_pct = r.pb_pct - pb_pct;
  r.gmm = max_specific_gravity(gse, r.pb_pct, gb);
  r.va_pct = air_voids(r.gmm, r.gmb);
  if (gsb) {
    r.vma_pct = vma(r.gmb, *gsb, aggregate_content(r.pb_pct));
    r.vfa_pct = vfa(r.vma_pct, r.va_pct);
  } else {
    r.vma_pct = r.vfa_pct = std::nan("");
  }
  return r;
}

namespace {
bool same(double a, double b) { return std::abs(a - b) < 1e-6; }
}  // namespace

double vma_minimum(double nmas_mm) {
  static const std::pair<double, double> table[] = {{37.5, 11.0}, {25.0, 12.0}, {19.0, 13.0},
                                                    {12.5, 14.0}, {9.5, 15.0},  {4.75, 16.0}};
  for (const auto& [size, vma_min] : table)
    if (same(size, nmas_mm)) return vma_min;
  throw InputError(fmt::format("NMAS {} mm has no VMA criterion (AASHTO M 323: 37.5, 25, 19, 12.5, 9.5, 4.75 mm)",
                               nmas_mm));
}

std::pair<double, double> vfa_range(double traffic, double nmas_mm) {
  if (!(traffic >= 0.0)) throw InputError(fmt::format("design traffic {} million ESALs is negative", traffic));
  vma_minimum(nmas_mm);  // validates the NMAS
  std::pair<double, double> r = traffic < 0.3 ? std::pair{70.0, 80.0}
                                : traffic < 3.0 ? std::pair{65.0, 78.0}
                                                : std::pair{65.0, 75.0};
  if (same(nmas_mm, 9.5) && traffic >= 3.0) r = {73.0, 76.0};
  if (same(nmas_mm, 4.75)) r = {75.0, 78.0};
  if (same(nmas_mm, 25.0) && traffic < 0.3) r.first = 67.0;
  if (same(nmas_mm, 37.5)) r.first = 64.0;
  return r;
}

std::pair<double, double> dust_proportion_range(double nmas_mm) {
  if (same(nmas_mm, 4.75)) return {0.9, 2.0};
  return {0.6, 1.2};
}

std::vector<Criterion> check_criteria(const Volumetrics& v, std::optional<double> nmas_mm,
                                      std::optional<double> traffic) {
  std::vector<Criterion> out;
  if (nmas_mm && v.vma_pct.known()) {
    Criterion c{"vma_pct", v.vma_pct.value, vma_minimum(*nmas_mm), std::nullopt, false};
    c.pass = c.value >= *c.min;
    out.push_back(c);
  }
  if (nmas_mm && traffic && v.vfa_pct.known()) {
    auto [lo, hi] = vfa_range(*traffic, *nmas_mm);
    Criterion c{"vfa_pct", v.vfa_pct.value, lo, hi, false};
    c.pass = c.value >= lo && c.value <= hi;
    out.push_back(c);
  }
  if (v.dust_proportion.known()) {
    auto [lo, hi] = dust_proportion_range(nmas_mm.value_or(0.0));
    Criterion c{"dust_proportion", v.dust_proportion.value, lo, hi, false};
    c.pass = c.value >= lo && c.value <= hi;
    out.push_back(c);
  }
  return out;
}

}  // namespace mix::volumetrics
