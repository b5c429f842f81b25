#include "mix/compaction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "mix/error.hpp"
#include "mix/volumetrics.hpp"

namespace mix::compaction {

namespace {

constexpr double pi = 3.14159265358979323846;

std::string num(double v) { return fmt::format("{:g}", v); }

std::string who(const Specimen& s) { return s.id.empty() ? std::string("specimen") : fmt::format("specimen '{}'", s.id); }

}  // namespace

// ---- %Gmm(N) -----------------------------------------------------------------------------

std::optional<std::string> value_problem(Field field, double v) {
  const bool positive = std::isfinite(v) && v > 0;
  switch (field) {
    case Field::gyration:
      // A gyratory compactor counts whole gyrations (AASHTO T 312).
      if (std::isfinite(v) && v >= 1 && v <= max_gyrations && v == std::floor(v)) return std::nullopt;
      return fmt::format("gyration {} is not a whole number from 1 to {}", num(v), num(max_gyrations));
    case Field::height:
      if (positive) return std::nullopt;
      return fmt::format("height {} mm is not a positive length", num(v));
    case Field::percent_gmm:
      if (positive && v <= 100) return std::nullopt;
      return fmt::format("%Gmm {} is outside (0, 100]", num(v));
    case Field::mass:
      if (positive) return std::nullopt;
      return fmt::format("mass {} g is not positive", num(v));
    case Field::diameter:
      if (positive) return std::nullopt;
      return fmt::format("mould diameter {} mm is not positive", num(v));
    case Field::gmb_final: return volumetrics::gravity_problem(v, "measured Gmb", "a compacted mixture");
    case Field::gmm: return volumetrics::gravity_problem(v, "Gmm", "a mixture");
  }
  return std::nullopt;
}

Curve compute_curve(const Specimen& s) {
  const std::string name = who(s);
  const auto& o = s.origin;
  // "WHERE: specimen 'ID'" for a value, "FILE: specimen 'ID'" for the whole specimen.
  auto at = [&](const std::string& where) {
    const std::string& w = where.empty() ? o.file : where;
    return w.empty() ? name : fmt::format("{}: {}", w, name);
  };
  auto at_point = [&](const std::vector<std::string>& where, std::size_t i) {
    return at(i < where.size() ? where[i] : std::string());
  };
  auto check = [&](Field f, double v, const std::string& where, const std::string& suffix = "") {
    if (auto problem = value_problem(f, v)) throw InputError(fmt::format("{}: {}{}", at(where), *problem, suffix));
  };
  const std::size_t n = s.gyrations.size();
  if (n < 2)
    throw InputError(fmt::format("{}: {} gyration(s) recorded; a compaction curve needs at least 2", at(""), n));
  for (std::size_t i = 0; i < n; ++i) {
    const double N = s.gyrations[i];
    check(Field::gyration, N, i < o.gyrations.size() ? o.gyrations[i] : "");
    if (i > 0 && !(N > s.gyrations[i - 1]))
      throw InputError(fmt::format("{}: gyrations must increase strictly, but N = {} follows N = {}",
                                   at_point(o.gyrations, i), num(N), num(s.gyrations[i - 1])));
  }
  Curve c;
  c.id = s.id;
  c.N = s.gyrations;
  const bool heights = !s.height_mm.empty();
  if (heights && !s.percent_gmm.empty())
    throw InputError(fmt::format("{}: give heights or %Gmm, not both", at("")));
  if (!heights && s.percent_gmm.empty()) throw InputError(fmt::format("{}: neither heights nor %Gmm given", at("")));
  const auto& values = heights ? s.height_mm : s.percent_gmm;
  if (values.size() != n)
    throw InputError(fmt::format("{}: {} {} for {} gyrations", at(""), values.size(), heights ? "heights" : "%Gmm values", n));
  for (std::size_t i = 0; i < n; ++i)
    check(heights ? Field::height : Field::percent_gmm, values[i], i < o.values.size() ? o.values[i] : "",
          fmt::format(" (N = {})", num(c.N[i])));
  if (heights) {
    for (std::size_t i = 1; i < n; ++i) {
      const double h = s.height_mm[i];
      if (h > s.height_mm[i - 1])
        throw InputError(fmt::format("{}: the height grows from {} mm at N = {} to {} mm at N = {}; a specimen "
                                     "cannot expand under gyration (check the column order or the units)",
                                     at_point(o.values, i), num(s.height_mm[i - 1]), num(c.N[i - 1]), num(h),
                                     num(c.N[i])));
    }
    if (!s.gmm)
      throw InputError(fmt::format("{}: heights given but no Gmm (Specimen::gmm)", at("")));
    check(Field::gmm, *s.gmm, o.gmm);
    if (!s.mass_g && !s.gmb_final)
      throw InputError(fmt::format("{}: heights given but neither the specimen mass (Specimen::mass_g) nor the "
                                   "measured final Gmb (Specimen::gmb_final); %Gmm cannot be computed",
                                   at("")));
    if (s.mass_g) check(Field::mass, *s.mass_g, o.mass_g);
    check(Field::diameter, s.diameter_mm, o.diameter_mm);
    if (s.gmb_final) check(Field::gmb_final, *s.gmb_final, o.gmb_final);
    c.height_mm = s.height_mm;
    const double area_cm2 = pi * std::pow(s.diameter_mm / 20.0, 2);
    const double h_final = s.height_mm.back();
    std::vector<double> est(n, NAN);
    if (s.mass_g) {
      for (std::size_t i = 0; i < n; ++i) est[i] = *s.mass_g / (area_cm2 * s.height_mm[i] / 10.0);
      // The mass, diameter and heights together must give a specific gravity a mixture
      // can have (mix::volumetrics::gravity_problem): this catches a mass in kg, a
      // diameter in m or heights in cm.
      if (volumetrics::gravity_problem(est.back(), "Gmb", "a compacted mixture"))
        throw InputError(fmt::format("{}: mass {} g in a {} mm mould at a height of {} mm (N = {}) gives an "
                                     "estimated Gmb of {:.4g}, outside {}-{}; check the mass, the diameter and the "
                                     "height units",
                                     at(o.mass_g), num(*s.mass_g), num(s.diameter_mm), num(h_final), num(c.N.back()),
                                     est.back(), volumetrics::gravity_min, volumetrics::gravity_max));
    }
    c.gmb.resize(n);
    c.percent_gmm.resize(n);
    if (s.gmb_final) {
      c.corrected = true;
      if (s.mass_g) c.correction_factor = *s.gmb_final / est.back();
      for (std::size_t i = 0; i < n; ++i) {
        c.gmb[i] = *s.gmb_final * h_final / s.height_mm[i];
        c.percent_gmm[i] = 100.0 * c.gmb[i] / *s.gmm;
      }
      c.basis = fmt::format("heights; Gmb corrected to the measured final Gmb {} (AASHTO T 312)", num(*s.gmb_final));
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        c.gmb[i] = est[i];
        c.percent_gmm[i] = 100.0 * est[i] / *s.gmm;
      }
      c.basis = fmt::format("heights; Gmb estimated from mass {} g and a {} mm cylinder, uncorrected", num(*s.mass_g),
                            num(s.diameter_mm));
    }
    // The densest point is the last (heights do not grow). Above 100 %Gmm the specimen
    // would be denser than its voidless mixture (AASHTO T 312: Gmb <= Gmm).
    if (c.percent_gmm.back() > 100.0) {
      if (s.gmb_final)
        throw InputError(fmt::format("{}: measured Gmb {} exceeds Gmm {}: a compacted specimen cannot be denser "
                                     "than its voidless mixture",
                                     at(o.gmb_final), num(*s.gmb_final), num(*s.gmm)));
      throw InputError(fmt::format("{}: the estimated Gmb {:.4g} at N = {} exceeds Gmm {} ({:.1f} %Gmm): a specimen "
                                   "cannot be denser than its voidless mixture; check the mass, the diameter, the "
                                   "height units and Gmm",
                                   at(o.mass_g), c.gmb.back(), num(c.N.back()), num(*s.gmm), c.percent_gmm.back()));
    }
  } else {
    for (std::size_t i = 1; i < n; ++i) {
      const double p = s.percent_gmm[i];
      if (p < s.percent_gmm[i - 1])
        throw InputError(fmt::format("{}: %Gmm falls from {} at N = {} to {} at N = {}; density cannot decrease "
                                     "under gyration",
                                     at_point(o.values, i), num(s.percent_gmm[i - 1]), num(c.N[i - 1]), num(p),
                                     num(c.N[i])));
    }
    c.percent_gmm = s.percent_gmm;
    c.basis = "%Gmm as given";
  }
  // Last, after the input checks: a specimen that does not densify has no compaction
  // curve, and no model, index or locking point computed from it could be trusted.
  if (std::all_of(values.begin(), values.end(), [&](double v) { return v == values.front(); }))
    throw NumericalError(fmt::format("{}: the {} stays {}{} from N = {} to N = {}: the specimen does not densify, so "
                                     "there is no compaction curve to analyse (check the {} column)",
                                     at(""), heights ? "height" : "%Gmm", num(values.front()), heights ? " mm" : "",
                                     num(c.N.front()), num(c.N.back()), heights ? "height" : "%Gmm"));
  return c;
}

double percent_gmm_at(const Curve& c, double n) {
  const auto& N = c.N;
  if (N.empty() || !(n >= N.front()) || !(n <= N.back())) return NAN;
  for (std::size_t i = 0; i < N.size(); ++i) {
    if (N[i] == n) return c.percent_gmm[i];
    if (N[i] > n) {
      const double t = (std::log(n) - std::log(N[i - 1])) / (std::log(N[i]) - std::log(N[i - 1]));
      return c.percent_gmm[i - 1] + t * (c.percent_gmm[i] - c.percent_gmm[i - 1]);
    }
  }
  return NAN;
}

double gyrations_to_reach(const Curve& c, double level) {
  const auto& y = c.percent_gmm;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (y[i] >= level) {
      if (i == 0) return c.N[0];
      const double t = (level - y[i - 1]) / (y[i] - y[i - 1]);
      return std::exp(std::log(c.N[i - 1]) + t * (std::log(c.N[i]) - std::log(c.N[i - 1])));
    }
  }
  return NAN;
}

// ---- criteria ------------------------------------------------------------------------------

const std::vector<TrafficLevel>& criteria_table(CriteriaTable table) {
  // Report Table 2.2 (AASHTO 2005). The %Gmm limits are not printed in Table 2.2; they
  // are AASHTO M 323's: <= 91.5 / 90.5 / 89.0 / 89.0 at Ninitial, 96.0 at Ndesign and
  // <= 98.0 at Nmaximum.
  static const std::vector<TrafficLevel> aashto = {
      {"<0.3", NAN, 0.3, 6, 50, 75, 91.5, 96.0, 98.0, "", NAN, NAN, 0},
      {"0.3 to <3.0", 0.3, 3.0, 7, 75, 115, 90.5, 96.0, 98.0, "", NAN, NAN, 0},
      {"3.0 to <30.0", 3.0, 30.0, 8, 100, 160, 89.0, 96.0, 98.0, "", NAN, NAN, 0},
      {">30.0", 30.0, NAN, 9, 125, 205, 89.0, 96.0, 98.0, "", NAN, NAN, 0},
  };
  // Report Table 2.1 (NCHRP 9-9, Brown & Buchanan 1999). The %Gmm at Nmaximum cell is
  // garbled in the report's text ("<08.0", "~70.0"); 98.0 is the limit Brown & Buchanan
  // kept from the original Superpave table.
  static const std::vector<TrafficLevel> nchrp = {
      {"<0.1", NAN, 0.1, 6, 50, 74, 91.5, 96.0, 98.0, "", NAN, NAN, 0},
      {"0.1 to <1.0", 0.1, 1.0, 7, 70, 107, 90.5, 96.0, 98.0, "", NAN, NAN, 0},
      {"1.0 to <30.0", 1.0, 30.0, 8, 100, 158, 89.0, 96.0, 98.0, "", NAN, NAN, 0},
      {">30.0", 30.0, NAN, 9, 130, 212, 89.0, 96.0, 98.0, "", NAN, NAN, 0},
  };
  // Report Table 2.3 (Prowell & Brown 2007): Ndesign only (they recommend dropping
  // Ninitial and Nmaximum); second column for binders PG 76-XX or mixes > 100 mm deep.
  static const std::vector<TrafficLevel> prowell = {
      {"<0.3", NAN, 0.3, 0, 50, 0, NAN, 96.0, NAN, "< 0.03", NAN, 0.03, 0},
      {"0.3 to <3.0", 0.3, 3.0, 0, 65, 0, NAN, 96.0, NAN, "0.03 to <0.23", 0.03, 0.23, 50},
      {"3.0 to <10.0", 3.0, 10.0, 0, 80, 0, NAN, 96.0, NAN, "0.23 to <0.925", 0.23, 0.925, 65},
      {"10 to <30.0", 10.0, 30.0, 0, 80, 0, NAN, 96.0, NAN, "0.925 to <2.5", 0.925, 2.5, 65},
      {">30", 30.0, NAN, 0, 100, 0, NAN, 96.0, NAN, ">2.5", 2.5, NAN, 80},
  };
  switch (table) {
    case CriteriaTable::aashto: return aashto;
    case CriteriaTable::nchrp_9_9: return nchrp;
    case CriteriaTable::prowell_brown: return prowell;
  }
  return aashto;
}

std::string criteria_name(CriteriaTable table) {
  switch (table) {
    case CriteriaTable::aashto: return "aashto";
    case CriteriaTable::nchrp_9_9: return "nchrp-9-9";
    case CriteriaTable::prowell_brown: return "prowell-brown";
  }
  return "aashto";
}

CriteriaTable parse_criteria(const std::string& name) {
  if (name == "aashto" || name == "table-2.2") return CriteriaTable::aashto;
  if (name == "nchrp-9-9" || name == "nchrp" || name == "table-2.1") return CriteriaTable::nchrp_9_9;
  if (name == "prowell-brown" || name == "table-2.3") return CriteriaTable::prowell_brown;
  throw InputError(fmt::format("unknown criteria table '{}' (choose aashto, nchrp-9-9 or prowell-brown)", name));
}

const TrafficLevel& traffic_level(CriteriaTable table, double esals) {
  if (!std::isfinite(esals) || esals < 0)
    throw InputError(fmt::format("design traffic {} million ESALs is not a non-negative number", num(esals)));
  for (const auto& row : criteria_table(table)) {
    const bool above = std::isnan(row.esals_min) || esals >= row.esals_min;
    const bool below = std::isnan(row.esals_max) || esals < row.esals_max;
    if (above && below) return row;
  }
  return criteria_table(table).back();
}

Criteria criteria_levels(const CriteriaOptions& o) {
  if (!std::isfinite(o.ndesign_tolerance) || o.ndesign_tolerance < 0)
    throw InputError(fmt::format("the tolerance on %Gmm at Ndesign, {}, is not a finite number >= 0",
                                 num(o.ndesign_tolerance)));
  for (auto [level, given] : {std::pair{"Ninitial", o.ninitial}, std::pair{"Ndesign", o.ndesign},
                              std::pair{"Nmaximum", o.nmax}})
    if (given && *given < 1) throw InputError(fmt::format("{} {} is not a number of gyrations >= 1", level, *given));
  Criteria out;
  out.table = criteria_name(o.table);
  const auto& rows = criteria_table(o.table);
  if (o.traffic_esals_million) {
    out.level = traffic_level(o.table, *o.traffic_esals_million);
  } else {
    // Without a traffic level: the row whose Ndesign matches --ndes, else 3 to <30 M.
    const TrafficLevel* pick = nullptr;
    if (o.ndesign)
      for (const auto& r : rows)
        if (r.ndesign == *o.ndesign) pick = &r;
    if (!pick) pick = &traffic_level(o.table, 3.0);
    out.level = *pick;
    out.note = fmt::format("design traffic not given: criteria of the {} million ESALs row", pick->traffic_text);
  }
  out.ninitial = o.ninitial.value_or(out.level.ninitial);
  out.ndesign = o.ndesign.value_or(out.level.ndesign);
  out.nmax = o.nmax.value_or(out.level.nmax);
  // AASHTO R 35 (gyratory compaction effort): Ninitial < Ndesign <= Nmaximum; 0 = a
  // level the table does not have (and none given).
  const bool ini_ok = out.ninitial == 0 || out.ninitial < out.ndesign;
  const bool max_ok = out.nmax == 0 || out.ndesign <= out.nmax;
  if (!ini_ok || !max_ok) {
    std::vector<std::string> levels;
    for (auto [level, value, given] : {std::tuple{"Ninitial", out.ninitial, o.ninitial.has_value()},
                                       std::tuple{"Ndesign", out.ndesign, o.ndesign.has_value()},
                                       std::tuple{"Nmaximum", out.nmax, o.nmax.has_value()}})
      if (value > 0)
        levels.push_back(fmt::format("{} {} ({})", level, value, given ? "given" : "from the " + out.table + " table"));
    throw InputError(fmt::format("gyration levels {} are out of order: AASHTO R 35 requires 1 <= Ninitial < Ndesign "
                                 "<= Nmaximum",
                                 fmt::join(levels, ", ")));
  }
  return out;
}

Criteria check_criteria(const Curve& c, const CriteriaOptions& o) {
  Criteria out = criteria_levels(o);
  auto at = [&](const std::string& what, int n, const std::string& req, auto pass_fn) {
    CriteriaCheck k;
    k.name = what;
    k.n = n;
    k.requirement = req;
    k.value = percent_gmm_at(c, n);
    k.interpolated = std::isfinite(k.value) && std::find(c.N.begin(), c.N.end(), static_cast<double>(n)) == c.N.end();
    if (std::isfinite(k.value)) k.pass = pass_fn(k.value);
    out.checks.push_back(k);
  };
  if (out.ninitial > 0 && std::isfinite(out.level.max_gmm_ninitial)) {
    const double lim = out.level.max_gmm_ninitial;
    at("%Gmm at Ninitial", out.ninitial, fmt::format("<= {:.1f}", lim), [lim](double v) { return v <= lim; });
  }
  if (out.ndesign > 0) {
    const double t = out.level.gmm_ndesign, tol = o.ndesign_tolerance;
    at("%Gmm at Ndesign", out.ndesign, fmt::format("{:.1f} +- {:.1f}", t, tol),
       [t, tol](double v) { return std::abs(v - t) <= tol + 1e-9; });
  }
  if (out.nmax > 0 && std::isfinite(out.level.max_gmm_nmax)) {
    const double lim = out.level.max_gmm_nmax;
    at("%Gmm at Nmaximum", out.nmax, fmt::format("<= {:.1f}", lim), [lim](double v) { return v <= lim; });
  }
  if (out.ndesign > 0) {
    const double t = superpave5_target_gmm, tol = o.ndesign_tolerance;
    at("Superpave 5: %Gmm at Ndesign", out.ndesign, fmt::format("{:.1f} +- {:.1f}", t, tol),
       [t, tol](double v) { return std::abs(v - t) <= tol + 1e-9; });
  }
  return out;
}

// ---- locking point ---------------------------------------------------------------------------

std::string locking_rule_name(LockingRule rule) {
  switch (rule) {
    case LockingRule::pine: return "pine";
    case LockingRule::pine_strict: return "pine-strict";
    case LockingRule::three_equal: return "three";
    case LockingRule::two_equal: return "two";
    case LockingRule::rate: return "rate";
  }
  return "pine";
}

LockingRule parse_locking_rule(const std::string& name) {
  if (name == "pine" || name == "2-2-3" || name == "3-2-2") return LockingRule::pine;
  if (name == "pine-strict" || name == "2-2-3-strict" || name == "3-2-2-strict") return LockingRule::pine_strict;
  if (name == "three" || name == "3") return LockingRule::three_equal;
  if (name == "two" || name == "2") return LockingRule::two_equal;
  if (name == "rate") return LockingRule::rate;
  throw InputError(
      fmt::format("unknown locking-point rule '{}' (choose pine, pine-strict, three, two or rate)", name));
}

double detect_resolution(const std::vector<double>& h) {
  for (double r : {1.0, 0.1, 0.01, 0.001}) {
    bool all = true;
    for (double v : h) {
      const double q = v / r;
      if (std::abs(q - std::round(q)) > 1e-6) {
        all = false;
        break;
      }
    }
    if (all) return r;
  }
  return 0.001;
}

LockingPoint locking_point(const Curve& c, const LockingOptions& o) {
  LockingPoint lp;
  lp.rule = locking_rule_name(o.rule);
  if (c.height_mm.empty()) {
    lp.note = "the locking point needs heights (the input gave %Gmm)";
    return lp;
  }
  const auto& h = c.height_mm;
  const auto& N = c.N;
  const std::size_t n = h.size();
  auto finish = [&](std::size_t i) {
    lp.found = true;
    lp.n = N[i];
    lp.percent_gmm = c.percent_gmm[i];
  };
  if (o.rule == LockingRule::rate) {
    if (!(o.rate_mm > 0) || !std::isfinite(o.rate_mm))
      throw InputError(fmt::format("the locking-point rate {} mm per gyration is not a finite number > 0", num(o.rate_mm)));
    lp.resolution_mm = NAN;
    for (std::size_t i = 1; i < n; ++i) {
      const double rate = (h[i - 1] - h[i]) / (N[i] - N[i - 1]);
      if (rate < o.rate_mm) {
        finish(i - 1);
        return lp;
      }
    }
    lp.note = fmt::format("the height decreases by at least {} mm per gyration throughout", num(o.rate_mm));
    return lp;
  }
  if (!(o.resolution_mm >= 0) || !std::isfinite(o.resolution_mm))
    throw InputError(fmt::format("the height resolution {} mm is not a finite number >= 0 (0 = detect)",
                                 num(o.resolution_mm)));
  const double res = o.resolution_mm > 0 ? o.resolution_mm : detect_resolution(h);
  lp.resolution_mm = res;
  std::vector<long long> q(n);
  for (std::size_t i = 0; i < n; ++i) q[i] = std::llround(h[i] / res);
  // Runs of equal (rounded) heights over consecutive gyrations.
  struct Run {
    std::size_t start, len;
  };
  std::vector<Run> runs;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && N[i] == N[i - 1] + 1 && q[i] == q[i - 1]) ++runs.back().len;
    else runs.push_back({i, 1});
  }
  auto adjacent = [&](const Run& a, const Run& b) { return N[b.start] == N[a.start + a.len - 1] + 1; };
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    if (o.rule == LockingRule::two_equal && r.len >= 2) return finish(r.start), lp;
    if (o.rule == LockingRule::three_equal && r.len >= 3) return finish(r.start), lp;
    const bool strict = o.rule == LockingRule::pine_strict;
    if ((o.rule == LockingRule::pine || strict) && r.len >= 3 && k >= 2) {
      // The two sets of two: at least two equal heights each, or exactly two (strict).
      const Run &a = runs[k - 2], &b = runs[k - 1];
      auto pair = [strict](const Run& x) { return strict ? x.len == 2 : x.len >= 2; };
      if (pair(a) && pair(b) && adjacent(a, b) && adjacent(b, r)) return finish(r.start), lp;
    }
  }
  std::size_t consecutive = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (N[i] == N[i - 1] + 1) ++consecutive;
  if (consecutive == 0)
    lp.note = "no consecutive gyrations recorded: the rule needs the height at every gyration";
  else if (o.rule == LockingRule::pine)
    lp.note = fmt::format("no run of three equal heights preceded by two runs of two or more (at {} mm)", num(res));
  else if (o.rule == LockingRule::pine_strict)
    lp.note = fmt::format("no run of three equal heights preceded by two runs of exactly two (at {} mm)", num(res));
  else
    lp.note = fmt::format("no run of {} equal heights (at {} mm)", o.rule == LockingRule::two_equal ? 2 : 3, num(res));
  return lp;
}

// ---- densification indices ------------------------------------------------------------------

namespace {

// Area above y(a) under the piecewise-linear curve (x, y) between x = a and x = b.
double area_above_start(const std::vector<double>& x, const std::vector<double>& y, double a, double b,
                        const std::function<double(double)>& value) {
  if (!(b > a)) return 0.0;
  const double y0 = value(a);
  std::vector<double> xs{a}, ys{value(a)};
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] > a && x[i] < b) xs.push_back(x[i]), ys.push_back(y[i]);
  xs.push_back(b);
  ys.push_back(value(b));
  double s = 0.0;
  for (std::size_t i = 1; i < xs.size(); ++i) s += 0.5 * (ys[i] + ys[i - 1] - 2.0 * y0) * (xs[i] - xs[i - 1]);
  return s;
}

}  // namespace

CompactionSlope compaction_slope(const std::vector<double>& nv, const std::vector<double>& percent_gmm) {
  const std::size_t n = nv.size();
  if (n != percent_gmm.size())
    throw InputError(fmt::format("compaction_slope: {} gyrations but {} %Gmm values", n, percent_gmm.size()));
  if (n < 2) throw InputError("compaction_slope: needs at least two gyrations");
  for (double x : nv)
    if (!(x > 0)) throw InputError(fmt::format("compaction_slope: gyration {}: N must be positive", x));
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += std::log10(nv[i]), my += percent_gmm[i];
  mx /= double(n);
  my /= double(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = std::log10(nv[i]) - mx;
    sxx += dx * dx;
    sxy += dx * (percent_gmm[i] - my);
  }
  if (!(sxx > 0)) throw InputError("compaction_slope: the gyrations are all the same");
  CompactionSlope out;
  out.slope = sxy / sxx;
  out.intercept = my - out.slope * mx;
  if (n > 2) {
    double ssr = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = percent_gmm[i] - out.intercept - out.slope * std::log10(nv[i]);
      ssr += r * r;
    }
    out.slope_se = std::sqrt(ssr / static_cast<double>(n - 2) / sxx);
  }
  return out;
}

Indices densification_indices(const Curve& c, int ninitial, const ModelFit* extend) {
  Indices out;
  const CompactionSlope line = compaction_slope(c.N, c.percent_gmm);
  out.slope = line.slope;
  out.slope_se = line.slope_se;
  out.intercept = line.intercept;
  const double data_n92 = gyrations_to_reach(c, 92.0), data_n98 = gyrations_to_reach(c, 98.0);
  auto data_value = [&c](double x) { return percent_gmm_at(c, x); };
  const bool use_model = extend && extend->ok;
  auto model_value = [extend](double x) { return extend->predict(x); };
  // Model curve sampled at every gyration for the trapezoids (the documented definition:
  // trapezoids in linear N). Only called with b <= max_gyrations, so at most 10,000
  // samples: a nearly flat curve's model can reach 92 %Gmm only at N = 1e30 or never.
  auto model_area = [&](double a, double b) {
    std::vector<double> xs, ys;
    for (double x = std::ceil(a); x < b; x += 1.0) xs.push_back(x), ys.push_back(model_value(x));
    return area_above_start(xs, ys, a, b, model_value);
  };
  // Gyrations for the model to reach a level; NaN beyond max_gyrations.
  auto model_reach = [&](double level) {
    const double n_level = inverse(extend->kind, extend->result.p, level);
    return n_level <= max_gyrations ? n_level : NAN;
  };
  auto beyond = [&](double level) {
    return fmt::format("the fitted {} curve does not reach {:.0f} %Gmm within {} gyrations", model_name(extend->kind),
                       level, num(max_gyrations));
  };
  auto index = [&](const char* label, double start_n, double end_level, double* result) {
    double end_n = gyrations_to_reach(c, end_level);
    const bool start_in_data = start_n >= c.N.front() && start_n <= c.N.back();
    if (std::isfinite(end_n) && start_in_data) {
      *result = end_n <= start_n ? 0.0 : area_above_start(c.N, c.percent_gmm, start_n, end_n, data_value);
      return;
    }
    if (use_model) {
      end_n = model_reach(end_level);
      if (std::isfinite(end_n)) {
        *result = end_n <= start_n ? 0.0 : model_area(start_n, end_n);
        out.extrapolated = true;
        out.notes.push_back(fmt::format("{} from the fitted {} curve (the data do not cover it)", label,
                                        model_name(extend->kind)));
        return;
      }
      if (std::isfinite(inverse(extend->kind, extend->result.p, end_level))) {
        out.notes.push_back(fmt::format("{} not available: {}", label, beyond(end_level)));
        return;
      }
    }
    out.notes.push_back(fmt::format("{} not available: the data {}", label,
                                    start_in_data ? fmt::format("do not reach {:.0f} %Gmm", end_level)
                                                  : fmt::format("do not include N = {}", num(start_n))));
  };
  index("CDI", ninitial, 92.0, &out.cdi);
  index("CEI", 8.0, 92.0, &out.cei);
  // TDI starts where the curve reaches 92 %.
  {
    double a = data_n92, b = data_n98;
    if (std::isfinite(a) && std::isfinite(b)) {
      out.tdi = area_above_start(c.N, c.percent_gmm, a, b, data_value);
    } else if (use_model) {
      a = model_reach(92.0);
      b = model_reach(98.0);
      if (std::isfinite(a) && std::isfinite(b)) {
        out.tdi = model_area(a, b);
        out.extrapolated = true;
        out.notes.push_back(
            fmt::format("TDI from the fitted {} curve (the data do not reach 98 %Gmm)", model_name(extend->kind)));
      } else if (std::isfinite(inverse(extend->kind, extend->result.p, 98.0))) {
        out.notes.push_back(fmt::format("TDI not available: {}", beyond(std::isfinite(a) ? 98.0 : 92.0)));
      } else {
        out.notes.push_back(fmt::format("TDI not available: the fitted {} curve does not reach 98 %Gmm",
                                        model_name(extend->kind)));
      }
    } else {
      out.notes.push_back(fmt::format("TDI not available: the data do not reach {} %Gmm", std::isfinite(a) ? 98 : 92));
    }
  }
  out.n92 = data_n92;
  out.n98 = data_n98;
  if (use_model) {
    if (!std::isfinite(out.n92)) out.n92 = model_reach(92.0);
    if (!std::isfinite(out.n98)) out.n98 = model_reach(98.0);
  }
  return out;
}

// ---- models ------------------------------------------------------------------------------

std::string model_name(ModelKind kind) {
  switch (kind) {
    case ModelKind::eq44: return "eq44";
    case ModelKind::loglinear: return "loglinear";
    case ModelKind::kww: return "kww";
    case ModelKind::invlog: return "invlog";
  }
  return "eq44";
}

ModelKind parse_model(const std::string& name) {
  for (auto k : all_models())
    if (model_name(k) == name) return k;
  throw InputError(fmt::format("unknown compaction model '{}' (choose eq44, loglinear, kww, invlog or all)", name));
}

const std::vector<ModelKind>& all_models() {
  static const std::vector<ModelKind> k = {ModelKind::eq44, ModelKind::loglinear, ModelKind::kww, ModelKind::invlog};
  return k;
}

double eq44_percent_gmm(double n, double phi0, double b, double tau0) {
  return 100.0 * (1.0 - (1.0 - phi0) / (1.0 + b * std::log1p(n / tau0)));  // Eq 4.4
}

fit::Model make_model(ModelKind kind) {
  fit::Model m;
  m.name = model_name(kind);
  using fit::Vector;
  switch (kind) {
    case ModelKind::eq44:
      m.names = {"phi0", "B", "tau0"};
      m.f = [](double N, const Vector& p) { return eq44_percent_gmm(N, p[0], p[1], p[2]); };
      m.gradient = [](double N, const Vector& p, Eigen::Ref<Vector> g) {
        const double L = std::log1p(N / p[2]), D = 1.0 + p[1] * L;
        const double dL = -N / (p[2] * (p[2] + N));
        g[0] = 100.0 / D;
        g[1] = 100.0 * (1.0 - p[0]) * L / (D * D);
        g[2] = 100.0 * (1.0 - p[0]) * p[1] * dL / (D * D);
      };
      m.lower = {0.0, 0.0, 1e-6};
      m.upper = {1.0, 1e4, 1e6};
      break;
    case ModelKind::loglinear:
      m.names = {"a", "k"};
      m.f = [](double N, const Vector& p) { return p[0] + p[1] * std::log10(N); };
      m.gradient = [](double N, const Vector&, Eigen::Ref<Vector> g) {
        g[0] = 1.0;
        g[1] = std::log10(N);
      };
      break;
    case ModelKind::kww:
      m.names = {"eta0", "eta_inf", "tau", "delta"};
      m.f = [](double N, const Vector& p) {
        return p[1] - (p[1] - p[0]) * std::exp(-std::pow(N / p[2], p[3]));
      };
      m.gradient = [](double N, const Vector& p, Eigen::Ref<Vector> g) {
        const double z = std::pow(N / p[2], p[3]), E = std::exp(-z), d = p[1] - p[0];
        g[0] = E;
        g[1] = 1.0 - E;
        g[2] = -d * E * p[3] * z / p[2];
        g[3] = d * E * z * std::log(N / p[2]);
      };
      m.lower = {0.0, 0.0, 1e-6, 0.01};
      m.upper = {100.0, 100.0, 1e6, 5.0};
      break;
    case ModelKind::invlog:
      m.names = {"rho0", "rho_inf", "B", "tau"};
      m.f = [](double N, const Vector& p) {
        return p[1] - (p[1] - p[0]) / (1.0 + p[2] * std::log1p(N / p[3]));
      };
      m.gradient = [](double N, const Vector& p, Eigen::Ref<Vector> g) {
        const double L = std::log1p(N / p[3]), D = 1.0 + p[2] * L, d = p[1] - p[0];
        const double dL = -N / (p[3] * (p[3] + N));
        g[0] = 1.0 / D;
        g[1] = 1.0 - 1.0 / D;
        g[2] = d * L / (D * D);
        g[3] = d * p[2] * dL / (D * D);
      };
      m.lower = {0.0, 0.0, 0.0, 1e-6};
      m.upper = {100.0, 100.0, 1e4, 1e6};
      break;
  }
  return m;
}

namespace {

std::vector<fit::Vector> starts_for(ModelKind kind, const Curve& c) {
  const auto& y = c.percent_gmm;
  const double ymin = *std::min_element(y.begin(), y.end()), ymax = *std::max_element(y.begin(), y.end());
  std::vector<double> logN;
  for (double N : c.N) logN.push_back(std::log10(N));
  const double nmid = std::exp(0.5 * (std::log(c.N.front()) + std::log(c.N.back())));
  std::vector<fit::Vector> s;
  auto vec = [](std::initializer_list<double> v) {
    fit::Vector x(static_cast<Eigen::Index>(v.size()));
    Eigen::Index i = 0;
    for (double d : v) x[i++] = d;
    return x;
  };
  switch (kind) {
    case ModelKind::eq44: {
      const double phi0 = std::clamp(ymin / 100.0 - 0.03, 0.3, 0.98);
      for (auto [B, tau] : {std::pair{2.0, 10.0}, std::pair{4.0, 40.0}, std::pair{8.0, 100.0}, std::pair{0.5, 1.0}})
        s.push_back(vec({phi0, B, tau}));
      break;
    }
    case ModelKind::loglinear: {
      double mx = 0, my = 0, sxx = 0, sxy = 0;
      for (std::size_t i = 0; i < y.size(); ++i) mx += logN[i], my += y[i];
      mx /= y.size();
      my /= y.size();
      for (std::size_t i = 0; i < y.size(); ++i) sxx += (logN[i] - mx) * (logN[i] - mx), sxy += (logN[i] - mx) * (y[i] - my);
      const double k = sxx > 0 ? sxy / sxx : 0.0;
      s.push_back(vec({my - k * mx, k}));
      break;
    }
    case ModelKind::kww: {
      const double e0 = std::max(1.0, ymin - 3.0), ei = std::min(99.9, ymax + 2.0);
      for (double d : {0.4, 0.7, 1.0}) s.push_back(vec({e0, ei, nmid, d}));
      s.push_back(vec({e0, std::min(99.9, ymax + 0.5), c.N.back(), 0.5}));
      break;
    }
    case ModelKind::invlog: {
      const double r0 = std::max(1.0, ymin - 3.0);
      for (auto [ri, B, tau] : {std::tuple{99.0, 4.0, 40.0}, std::tuple{std::min(99.9, ymax + 1.0), 2.0, 10.0},
                                std::tuple{99.9, 8.0, 100.0}, std::tuple{std::min(99.9, ymax + 3.0), 1.0, 5.0}})
        s.push_back(vec({r0, ri, B, tau}));
      break;
    }
  }
  return s;
}

}  // namespace

ModelFit fit_model(const Curve& c, ModelKind kind, const fit::Options& options) {
  ModelFit mf;
  mf.kind = kind;
  mf.model = make_model(kind);
  const std::size_t k = mf.model.names.size();
  if (c.N.size() <= k) {
    mf.message = fmt::format("{} points cannot fit {} parameters with any uncertainty (need at least {})", c.N.size(),
                             k, k + 1);
    return mf;
  }
  try {
    mf.result = fit::curve_fit(mf.model, c.N, c.percent_gmm, {}, starts_for(kind, c), options);
    mf.ok = mf.result.converged;
    if (!mf.ok) mf.message = mf.result.message;
    // Never a fit statistic that is not a number. A flat curve (no variation) has no R²:
    // the fit fails. An exact fit (zero residuals: noise-free data) keeps its parameters,
    // but has no AIC or BIC (mix::fit leaves them NaN) and so no Akaike weight.
    const auto& r = mf.result;
    const bool exact = r.ssr == 0.0;
    if (mf.ok && !(std::isfinite(r.r2) && std::isfinite(r.rmse) && r.se.allFinite() &&
                   (exact || (std::isfinite(r.aic) && std::isfinite(r.bic))))) {
      mf.ok = false;
      mf.message = std::isfinite(r.r2) ? "the fit statistics (RMSE, AIC, standard errors) are not all numbers"
                                       : "the %Gmm values do not vary: no curve to fit (R² undefined)";
    } else if (mf.ok && exact) {
      mf.message = "exact fit (zero residuals): no AIC, BIC or Akaike weight";
    }
  } catch (const NumericalError& e) {
    mf.message = e.what();
  }
  return mf;
}

std::vector<ModelFit> fit_models(const Curve& c, const std::vector<ModelKind>& kinds, const fit::Options& options) {
  std::vector<ModelFit> fits;
  for (auto k : kinds) fits.push_back(fit_model(c, k, options));
  double best = INFINITY;
  for (const auto& f : fits)
    if (f.ok && std::isfinite(f.result.aic)) best = std::min(best, f.result.aic);
  double total = 0;
  for (auto& f : fits)
    if (f.ok && std::isfinite(f.result.aic)) {
      f.delta_aic = f.result.aic - best;
      total += std::exp(-0.5 * f.delta_aic);
    }
  for (auto& f : fits)
    if (f.ok && std::isfinite(f.delta_aic)) f.akaike_weight = std::exp(-0.5 * f.delta_aic) / total;
  return fits;
}

double inverse(ModelKind kind, const fit::Vector& p, double target) {
  double N = NAN;
  switch (kind) {
    case ModelKind::eq44: {
      const double T = target / 100.0;
      if (T >= 1.0) return NAN;
      if (T <= p[0]) return 0.0;
      N = p[2] * std::expm1(((1.0 - p[0]) / (1.0 - T) - 1.0) / p[1]);
      break;
    }
    case ModelKind::loglinear:
      if (!(p[1] > 0)) return NAN;
      N = std::pow(10.0, (target - p[0]) / p[1]);
      break;
    case ModelKind::kww:
      if (target >= p[1]) return NAN;
      if (target <= p[0]) return 0.0;
      N = p[2] * std::pow(-std::log((p[1] - target) / (p[1] - p[0])), 1.0 / p[3]);
      break;
    case ModelKind::invlog:
      if (target >= p[1]) return NAN;
      if (target <= p[0]) return 0.0;
      N = p[3] * std::expm1(((p[1] - p[0]) / (p[1] - target) - 1.0) / p[2]);
      break;
  }
  return std::isfinite(N) ? N : NAN;
}

Prediction gyrations_for(const ModelFit& m, double target) {
  Prediction pr;
  pr.target = target;
  if (!m.ok) {
    pr.note = "the model did not fit";
    return pr;
  }
  pr.n = inverse(m.kind, m.result.p, target);
  if (!std::isfinite(pr.n)) {
    pr.note = fmt::format("the fitted {} curve never reaches {:g} %Gmm", model_name(m.kind), target);
    return pr;
  }
  if (pr.n > max_gyrations) {
    pr.n = NAN;
    pr.note = fmt::format("the fitted {} curve does not reach {:g} %Gmm within {} gyrations", model_name(m.kind),
                          target, num(max_gyrations));
    return pr;
  }
  if (!(pr.n > 0)) {
    pr.note = "the target is below the curve's initial density";
    return pr;
  }
  const double se_log = fit::delta_method_se(
      [&m, target](const fit::Vector& p) {
        const double n = inverse(m.kind, p, target);
        return n > 0 ? std::log(n) : NAN;
      },
      m.result);
  if (std::isfinite(se_log)) {
    pr.se = pr.n * se_log;
    const double t = std::isfinite(m.result.t_critical) ? m.result.t_critical : 1.96;
    pr.ci_low = pr.n * std::exp(-t * se_log);
    pr.ci_high = pr.n * std::exp(t * se_log);
    if (!(pr.ci_high <= max_gyrations)) {
      pr.ci_high = NAN;
      pr.note = fmt::format("the upper limit is beyond {} gyrations", num(max_gyrations));
    }
  } else {
    pr.note = "uncertainty not available";
  }
  return pr;
}

}  // namespace mix::compaction
