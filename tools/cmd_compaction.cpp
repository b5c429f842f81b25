// mixtool compaction: gyratory compaction curves — %Gmm(N) from heights, Superpave
// criteria, locking point, densification indices, curve models and the gyrations to a
// target density, plus a compaction-curve figure.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>

#include "cli_common.hpp"
#include "mix/io/compaction_table.hpp"
#include "mix/io/output.hpp"
#include "mix/compaction.hpp"
#include "mix/error.hpp"
#include "mix/io/figure.hpp"

namespace mixtool {
namespace {

using mix::io::Cell;
namespace cp = mix::compaction;

struct CompactionOptions {
  InputOptions in;
  OutputOptions out;
  std::string gmm, gmb_final, mass_g, diameter_mm;
  bool use_percent = false;
  std::optional<int> ndes, nini, nmax;
  std::optional<double> traffic;
  std::string criteria = "aashto";
  double tolerance = cp::CriteriaOptions{}.ndesign_tolerance;  // defaults from the library structs
  std::string models = "all";
  std::string targets = "95";
  std::string locking = "pine";
  double resolution = cp::LockingOptions{}.resolution_mm;
  double locking_rate = cp::LockingOptions{}.rate_mm;
  std::string specimen;
  std::string figure;
  bool no_figure = false;
  std::string figure_formats = "svg";
  bool figure_asked = false;  // --figure or --figure-format given (the figure is on by default)
};

// "2.431" (every specimen) or "SP5-1=2.431,SP5-2=2.431" (per specimen).
struct PerSpecimen {
  std::optional<double> all;
  std::map<std::string, double> by_id;
  std::string option;

  std::optional<double> get(const std::string& id) const {
    auto it = by_id.find(id);
    if (it != by_id.end()) return it->second;
    return all;
  }
};

double parse_number(const std::string& text, const std::string& option) {
  try {
    std::size_t used = 0;
    double v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw mix::InputError(fmt::format("{}: '{}' is not a number", option, text));
  }
}

// Each value is checked as compute_curve checks it (cp::value_problem: gravities 1-4,
// mass and diameter positive), so that the message names the option.
PerSpecimen parse_per_specimen(const std::string& text, const std::string& option, cp::Field field) {
  PerSpecimen p;
  p.option = option;
  if (text.empty()) return p;
  auto value = [&](const std::string& number, const std::string& item) {
    const double v = parse_number(number, option);
    if (auto problem = cp::value_problem(field, v)) throw mix::InputError(fmt::format("{} {}: {}", option, item, *problem));
    return v;
  };
  for (const auto& item : split_list(text)) {
    auto eq = item.rfind('=');
    if (eq == std::string::npos) {
      if (p.all) throw mix::InputError(fmt::format("{}: give one value, or ID=value pairs", option));
      p.all = value(item, item);
    } else {
      p.by_id[item.substr(0, eq)] = value(item.substr(eq + 1), item);
    }
  }
  return p;
}

std::optional<std::size_t> find_any(const mix::io::Table& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (auto i = t.find(n)) return i;
  return std::nullopt;
}

struct Loaded {
  std::string source;
  std::vector<cp::Specimen> specimens;
  bool heights = false;
};

Loaded load(const CompactionOptions& o) {
  std::vector<std::string> notes;  // heights in inches, a wide table (mix/io/compaction_table.hpp)
  auto t = mix::io::compaction_long_form(load_table(o.in), notes);
  for (const auto& n : notes) std::cerr << "mixtool: " << mix::io::printable(n) << '\n';
  Loaded L;
  L.source = t.source;
  auto n_col = find_any(t, {"N", "n", "gyration", "gyrations", "gyration_number"});
  if (!n_col)
    throw mix::InputError(fmt::format("{}: no gyration column (expected 'N' or 'gyration'; columns: {})", t.source,
                                      fmt::join(t.names(), ", ")));
  auto h_col = find_any(t, {"height_mm", "height", "h_mm"});
  auto p_col = find_any(t, {"percent_gmm", "%Gmm", "pct_gmm", "gmm_pct"});
  if (o.use_percent && !p_col)
    throw mix::InputError(fmt::format("{}: --use-percent-gmm but no 'percent_gmm' column", t.source));
  if (!h_col && !p_col)
    throw mix::InputError(fmt::format("{}: neither a 'height_mm' nor a 'percent_gmm' column (columns: {})", t.source,
                                      fmt::join(t.names(), ", ")));
  const bool heights = h_col && !o.use_percent;
  L.heights = heights;
  const std::size_t value_col = heights ? *h_col : *p_col;
  auto s_col = find_any(t, {"specimen", "specimen_id", "sample"});
  auto mass_col = find_any(t, {"mass_g", "mass"});
  auto diam_col = find_any(t, {"diameter_mm", "diameter"});
  auto gmb_col = find_any(t, {"gmb_final", "gmb"});
  auto gmm_col = find_any(t, {"gmm"});
  for (auto c : {std::optional<std::size_t>(*n_col), std::optional<std::size_t>(value_col), mass_col, diam_col,
                 gmb_col, gmm_col})
    if (c) mix::io::numeric_column(t, t.columns[*c].name);
  std::vector<std::size_t> needed{*n_col, value_col};
  auto rows = usable_rows(t, needed, o.in);
  // With heights the %Gmm column is not used, but an impossible value in it (1e308, -1)
  // says the file is wrong: an error naming the cell, as when it is used.
  if (heights && p_col) {
    const auto& pc = mix::io::numeric_column(t, t.columns[*p_col].name);
    for (std::size_t r : rows)
      if (!pc.is_missing(r))
        if (auto problem = cp::value_problem(cp::Field::percent_gmm, pc.value(r)))
          throw mix::InputError(fmt::format("{}: {} (the column is checked though the heights are used)",
                                            t.where(r, *p_col), *problem));
  }
  std::vector<std::string> ids;
  std::vector<std::uint32_t> code(rows.size(), 0);
  if (s_col) {
    auto g = mix::io::group_codes(t, *s_col, rows);
    ids = g.levels;
    code = g.code;
  } else {
    std::string stem = o.in.file == "-" ? "specimen" : std::filesystem::path(o.in.file).stem().string();
    ids = {stem};
  }
  const auto gmm = parse_per_specimen(o.gmm, "--gmm", cp::Field::gmm);
  const auto gmb = parse_per_specimen(o.gmb_final, "--gmb-final", cp::Field::gmb_final);
  const auto mass = parse_per_specimen(o.mass_g, "--mass-g", cp::Field::mass);
  const auto diam = parse_per_specimen(o.diameter_mm, "--diameter-mm", cp::Field::diameter);
  for (const auto* p : {&gmm, &gmb, &mass, &diam})
    for (const auto& [id, v] : p->by_id)
      if (std::find(ids.begin(), ids.end(), id) == ids.end())
        throw mix::InputError(fmt::format("{}: no specimen '{}' in {} (specimens: {})", p->option, id, t.source,
                                          fmt::join(ids, ", ")));
  std::vector<cp::Specimen> specimens(ids.size());
  // A per-specimen value from a column: constant within the specimen; the cell it was
  // first read from is its origin in messages.
  struct FromColumn {
    std::optional<double> value;
    std::string where;
  };
  auto column_value = [&](std::optional<std::size_t> col, std::size_t row, cp::Specimen& s, FromColumn& slot,
                          const char* what) {
    if (!col) return;
    const auto& c = t.columns[*col];
    if (c.is_missing(row)) return;
    const double v = c.value(row);
    if (slot.value && *slot.value != v)
      throw mix::InputError(fmt::format("{}: {} changes within specimen '{}' ({} and {})", t.where(row, *col), what,
                                        s.id, *slot.value, v));
    if (!slot.value) slot = {v, t.where(row, *col)};
  };
  std::vector<FromColumn> col_mass(ids.size()), col_diam(ids.size()), col_gmb(ids.size()), col_gmm(ids.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::size_t r = rows[k];
    auto& s = specimens[code[k]];
    s.id = ids[code[k]];
    s.gyrations.push_back(t.columns[*n_col].value(r));
    (heights ? s.height_mm : s.percent_gmm).push_back(t.columns[value_col].value(r));
    // Where each point came from, so that compute_curve names file:line:field (column).
    s.origin.gyrations.push_back(t.where(r, *n_col));
    s.origin.values.push_back(t.where(r, value_col));
    column_value(mass_col, r, s, col_mass[code[k]], "mass");
    column_value(diam_col, r, s, col_diam[code[k]], "diameter");
    column_value(gmb_col, r, s, col_gmb[code[k]], "Gmb");
    column_value(gmm_col, r, s, col_gmm[code[k]], "Gmm");
  }
  for (std::size_t i = 0; i < specimens.size(); ++i) {
    auto& s = specimens[i];
    s.id = ids[i];
    s.origin.file = t.source;
    // An option's value (per specimen or for all) wins over the column's.
    auto pick = [&](const PerSpecimen& opt, const FromColumn& col, std::string& origin) {
      if (auto v = opt.get(s.id)) {
        origin = opt.option;
        return v;
      }
      origin = col.where;
      return col.value;
    };
    s.mass_g = pick(mass, col_mass[i], s.origin.mass_g);
    s.gmb_final = pick(gmb, col_gmb[i], s.origin.gmb_final);
    s.gmm = pick(gmm, col_gmm[i], s.origin.gmm);
    if (auto d = pick(diam, col_diam[i], s.origin.diameter_mm)) s.diameter_mm = *d;
    if (diam_col && !col_diam[i].value && !diam.get(s.id) && heights)
      throw mix::InputError(fmt::format("{}: specimen '{}' has no value in the '{}' column (give it, or --diameter-mm)",
                                        t.source, s.id, t.columns[*diam_col].name));
    if (mass_col && !s.mass_g && heights && !s.gmb_final)
      throw mix::InputError(fmt::format("{}: specimen '{}' has no value in the '{}' column (give it, --mass-g or "
                                        "--gmb-final)",
                                        t.source, s.id, t.columns[*mass_col].name));
  }
  if (!o.specimen.empty()) {
    auto keep = split_list(o.specimen);
    std::vector<cp::Specimen> sel;
    for (const auto& id : keep) {
      auto it = std::find_if(specimens.begin(), specimens.end(), [&](const cp::Specimen& s) { return s.id == id; });
      if (it == specimens.end())
        throw mix::InputError(fmt::format("--specimen: no specimen '{}' in {} (specimens: {})", id, t.source,
                                          fmt::join(ids, ", ")));
      sel.push_back(*it);
    }
    specimens = sel;
  }
  L.specimens = specimens;
  return L;
}

nlohmann::json jnum(double v) { return mix::io::json_number(v); }

// A value that is not available prints as the missing-value token (a note says why).
Cell opt_fixed(double v, int d) { return std::isfinite(v) ? Cell::fixed(v, d) : Cell::missing(); }
Cell opt_sig(double v, int d) { return std::isfinite(v) ? Cell::sig(v, d) : Cell::missing(); }

std::string pm(double v, double se, int sig = 4) {
  if (!std::isfinite(v)) return "-";
  if (!std::isfinite(se)) return fmt::format("{:.{}g}", v, sig);
  return fmt::format("{:.{}g} ± {:.2g}", v, sig, se);
}

// The options first, before the data: the criteria levels (1 <= Ninitial < Ndesign <=
// Nmaximum, AASHTO R 35; a finite tolerance >= 0), the locking-point settings, the
// models and the target densities.
struct Settings {
  cp::CriteriaOptions criteria;
  cp::LockingOptions locking;
  std::vector<cp::ModelKind> kinds;
  std::vector<double> targets;
};

Settings parse_settings(const CompactionOptions& o) {
  (void)mix::io::figure_formats(o.figure_formats);  // checked even when no figure is asked for
  Settings st;
  auto& co = st.criteria;
  co.table = cp::parse_criteria(o.criteria);
  co.traffic_esals_million = o.traffic;
  co.ndesign = o.ndes;
  co.ninitial = o.nini;
  co.nmax = o.nmax;
  co.ndesign_tolerance = o.tolerance;
  cp::criteria_levels(co);
  auto& lo = st.locking;
  lo.rule = cp::parse_locking_rule(o.locking);
  lo.resolution_mm = o.resolution;
  lo.rate_mm = o.locking_rate;
  if (!(o.resolution >= 0) || !std::isfinite(o.resolution))
    throw mix::InputError(fmt::format("--height-resolution {}: not a finite number >= 0 mm (0 = detect)", o.resolution));
  if (!(o.locking_rate > 0) || !std::isfinite(o.locking_rate))
    throw mix::InputError(fmt::format("--locking-rate {}: not a finite number > 0 mm per gyration", o.locking_rate));
  auto add_kind = [&](cp::ModelKind k) {
    if (std::find(st.kinds.begin(), st.kinds.end(), k) == st.kinds.end()) st.kinds.push_back(k);
  };
  for (const auto& m : split_list(o.models)) {
    if (m == "all") {
      for (auto k : cp::all_models()) add_kind(k);
    } else {
      add_kind(cp::parse_model(m));
    }
  }
  if (st.kinds.empty()) throw mix::InputError("--model: no model named");
  for (const auto& s : split_list(o.targets)) {
    const double v = parse_number(s, "--target");
    if (!(v > 0 && v < 100)) throw mix::InputError(fmt::format("--target {} is not a %Gmm in (0, 100)", s));
    st.targets.push_back(v);
  }
  return st;
}

// Everything the specimens add to: the tables, their JSON, the figure and the notes.
struct Output {
  mix::io::TextTable points, checks, locking, indices, fits, params, preds;
  nlohmann::json jspecimens = nlohmann::json::array();
  mix::io::Figure fig;
  std::vector<int> ndes_seen;
  double nmax_plot = 1;
  cp::Criteria last_criteria;
  std::vector<std::string> notes;
};

Output make_output(const Settings& st) {
  Output out;
  out.points.title = "%Gmm by gyration";
  out.points.id = "compaction_points";
  out.points.header = {"Specimen", "N", "Height, mm", "Gmb", "%Gmm"};
  out.checks.id = "compaction_criteria";
  out.checks.header = {"Specimen", "Check", "N", "%Gmm", "Requirement", "Result"};
  out.locking.title = fmt::format("Locking point (rule: {})", cp::locking_rule_name(st.locking.rule));
  out.locking.id = "compaction_locking_point";
  out.locking.header = {"Specimen", "N", "%Gmm", "Resolution, mm", "Note"};
  out.indices.title = "Densification indices (areas in %Gmm x gyrations) and slope per log10 N";
  out.indices.id = "compaction_indices";
  out.indices.header = {"Specimen", "N at 92 %", "N at 98 %", "CDI", "CEI", "TDI", "Slope", "Slope SE"};
  out.fits.title = "Model fits (%Gmm); dAIC and weights within each specimen";
  out.fits.id = "compaction_fits";
  out.fits.header = {"Specimen", "Model", "Parameters (± SE)", "RMSE", "R²", "AIC", "BIC", "dAIC", "Weight"};
  out.params.title = "Model parameters with 95 % confidence intervals";
  out.params.id = "compaction_parameters";
  out.params.header = {"Specimen", "Model", "Parameter", "Estimate", "SE", "CI low", "CI high"};
  out.preds.title = "Gyrations to reach the target %Gmm (95 % interval from the delta method on ln N)";
  out.preds.id = "compaction_predictions";
  out.preds.header = {"Specimen", "Model", "Target %Gmm", "N", "SE", "CI low", "CI high", "Note"};
  out.fig.title = "Gyratory compaction curve";
  out.fig.xlabel = "Gyrations, N";
  out.fig.ylabel = "%Gmm";
  out.fig.logx = true;
  out.fig.key = "bottom right";
  return out;
}

nlohmann::json add_points(Output& out, const std::string& id, const cp::Curve& c) {
  nlohmann::json jp = nlohmann::json::array();
  for (std::size_t i = 0; i < c.N.size(); ++i) {
    const double h = c.height_mm.empty() ? NAN : c.height_mm[i];
    const double g = c.gmb.empty() ? NAN : c.gmb[i];
    out.points.rows.push_back({id, Cell::sig(c.N[i], 6), opt_fixed(h, 1), opt_fixed(g, 3), Cell::fixed(c.percent_gmm[i], 2)});
    jp.push_back({{"N", c.N[i]}, {"height_mm", jnum(h)}, {"gmb", jnum(g)}, {"percent_gmm", c.percent_gmm[i]}});
  }
  return jp;
}

nlohmann::json add_criteria(Output& out, const std::string& id, const cp::Criteria& k) {
  nlohmann::json jc = nlohmann::json::array();
  for (const auto& ch : k.checks) {
    std::string result = ch.pass ? (*ch.pass ? "pass" : "FAIL") : "not in the data";
    out.checks.rows.push_back({id, ch.name, Cell::integer(static_cast<long long>(ch.n)),
                               opt_fixed(ch.value, 2), ch.requirement,
                               result + (ch.interpolated ? " (interpolated)" : "")});
    jc.push_back({{"name", ch.name}, {"n", ch.n}, {"percent_gmm", jnum(ch.value)}, {"requirement", ch.requirement},
                  {"pass", ch.pass ? nlohmann::json(*ch.pass) : nlohmann::json(nullptr)},
                  {"interpolated", ch.interpolated}});
  }
  if (std::find(out.ndes_seen.begin(), out.ndes_seen.end(), k.ndesign) == out.ndes_seen.end())
    out.ndes_seen.push_back(k.ndesign);
  out.last_criteria = k;
  return jc;
}

nlohmann::json add_locking(Output& out, const std::string& id, const cp::LockingPoint& lp) {
  out.locking.rows.push_back({id, lp.found ? Cell::sig(lp.n, 6) : Cell::missing(), opt_fixed(lp.percent_gmm, 2),
                              opt_sig(lp.resolution_mm, 3), lp.note});
  return {{"rule", lp.rule}, {"found", lp.found}, {"n", jnum(lp.n)}, {"percent_gmm", jnum(lp.percent_gmm)},
          {"resolution_mm", jnum(lp.resolution_mm)}, {"note", lp.note}};
}

// The fit table rows and JSON of every model; returns the best fit by AIC (or null).
const cp::ModelFit* add_models(Output& out, const std::string& id, const std::vector<cp::ModelFit>& fitted,
                               nlohmann::json& jm) {
  const cp::ModelFit* best = nullptr;
  // An exact fit (ok, AIC NaN: zero residuals) ranks first.
  auto aic_rank = [](const cp::ModelFit& f) { return std::isnan(f.result.aic) ? -INFINITY : f.result.aic; };
  for (const auto& f : fitted)
    if (f.ok && (!best || aic_rank(f) < aic_rank(*best))) best = &f;
  jm = nlohmann::json::array();
  for (const auto& f : fitted) {
    nlohmann::json jf{{"model", cp::model_name(f.kind)}, {"ok", f.ok}, {"message", f.message}};
    if (!f.ok) {
      out.fits.rows.push_back({id, cp::model_name(f.kind), "failed: " + f.message, "", "", "", "", "", ""});
      jm.push_back(jf);
      continue;
    }
    const auto& r = f.result;
    if (!f.message.empty()) out.notes.push_back(fmt::format("{}: {}: {}", id, cp::model_name(f.kind), f.message));
    std::string ptxt;
    nlohmann::json jpar = nlohmann::json::array();
    for (std::size_t j = 0; j < r.names.size(); ++j) {
      const auto J = static_cast<Eigen::Index>(j);
      ptxt += fmt::format("{}{} = {}{}", j ? ", " : "", r.names[j], pm(r.p[J], r.se[J]), r.at_bound[j] ? " (at bound)" : "");
      out.params.rows.push_back({id, cp::model_name(f.kind), r.names[j], opt_sig(r.p[J], 6), opt_sig(r.se[J], 3),
                                 opt_sig(r.ci_low[J], 6), opt_sig(r.ci_high[J], 6)});
      jpar.push_back({{"name", r.names[j]}, {"estimate", jnum(r.p[J])}, {"se", jnum(r.se[J])},
                      {"ci_low", jnum(r.ci_low[J])}, {"ci_high", jnum(r.ci_high[J])}, {"at_bound", r.at_bound[j]}});
    }
    // fit_model() fails a fit whose statistics are not finite; "-" guards the rest.
    out.fits.rows.push_back({id, cp::model_name(f.kind), ptxt, opt_sig(r.rmse, 3), opt_fixed(r.r2, 5),
                             opt_fixed(r.aic, 2), opt_fixed(r.bic, 2), opt_fixed(f.delta_aic, 2),
                             opt_fixed(f.akaike_weight, 3)});
    nlohmann::json corr = nlohmann::json::array();
    for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index j = 0; j < r.correlation.cols(); ++j) row.push_back(jnum(r.correlation(i, j)));
      corr.push_back(row);
    }
    jf.update({{"parameters", jpar}, {"rmse", jnum(r.rmse)}, {"r2", jnum(r.r2)}, {"aic", jnum(r.aic)},
               {"bic", jnum(r.bic)}, {"delta_aic", jnum(f.delta_aic)}, {"akaike_weight", jnum(f.akaike_weight)},
               {"n", r.n}, {"dof", r.dof}, {"sigma", jnum(r.sigma)}, {"correlation", corr}});
    jm.push_back(jf);
  }
  return best;
}

nlohmann::json add_indices(Output& out, const std::string& id, const cp::Indices& idx) {
  out.indices.rows.push_back({id, opt_fixed(idx.n92, 1), opt_fixed(idx.n98, 1), opt_fixed(idx.cdi, 1),
                              opt_fixed(idx.cei, 1), opt_fixed(idx.tdi, 1), Cell::fixed(idx.slope, 3),
                              opt_fixed(idx.slope_se, 3)});
  for (const auto& n : idx.notes) out.notes.push_back(fmt::format("{}: {}", id, n));
  return {{"cdi", jnum(idx.cdi)}, {"cei", jnum(idx.cei)}, {"tdi", jnum(idx.tdi)}, {"n92", jnum(idx.n92)},
          {"n98", jnum(idx.n98)}, {"extrapolated", idx.extrapolated}, {"slope", jnum(idx.slope)},
          {"slope_se", jnum(idx.slope_se)}, {"intercept", jnum(idx.intercept)}, {"notes", idx.notes}};
}

nlohmann::json add_predictions(Output& out, const std::string& id, const cp::Curve& c,
                               const std::vector<cp::ModelFit>& fitted, const std::vector<double>& targets) {
  nlohmann::json jpr = nlohmann::json::array();
  for (const auto& f : fitted) {
    if (!f.ok) continue;
    for (double target : targets) {
      auto pr = cp::gyrations_for(f, target);
      std::string note = pr.note;
      if (std::isfinite(pr.n) && pr.n > c.N.back())
        note = (note.empty() ? "" : note + "; ") + fmt::format("beyond the data (N <= {:g})", c.N.back());
      out.preds.rows.push_back({id, cp::model_name(f.kind), Cell::sig(target, 4), opt_fixed(pr.n, 1), opt_fixed(pr.se, 1),
                                opt_fixed(pr.ci_low, 1), opt_fixed(pr.ci_high, 1), note});
      jpr.push_back({{"model", cp::model_name(f.kind)}, {"target", target}, {"n", jnum(pr.n)}, {"se", jnum(pr.se)},
                     {"ci_low", jnum(pr.ci_low)}, {"ci_high", jnum(pr.ci_high)}, {"note", note}});
    }
  }
  return jpr;
}

// The specimen's points, its model line (the one model asked for, else the best by AIC)
// and its locking point, in the specimen's colour.
void add_figure_series(Output& out, std::size_t si, const std::string& id, const cp::Curve& c,
                       const std::vector<cp::ModelFit>& fitted, const cp::ModelFit* best, const cp::LockingPoint& lp,
                       std::size_t model_count) {
  static const char* const palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                        "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  const std::string color = palette[si % 8];
  mix::io::Series pts;
  pts.title = id;
  pts.x = c.N;
  pts.y = c.percent_gmm;
  pts.style = "points";
  pts.color = color;
  pts.point_type = 7 + 2 * static_cast<int>(si % 4);
  out.fig.series.push_back(pts);
  out.nmax_plot = std::max(out.nmax_plot, c.N.back());
  const cp::ModelFit* drawn = model_count == 1 ? (fitted.front().ok ? &fitted.front() : nullptr) : best;
  if (drawn) {
    mix::io::Series line;
    line.title = fmt::format("{} {}", id, cp::model_name(drawn->kind));
    line.style = "lines";
    line.color = color;
    for (int i = 0; i <= 200; ++i) {
      const double n = std::exp(std::log(c.N.front()) + (std::log(c.N.back()) - std::log(c.N.front())) * i / 200.0);
      line.x.push_back(n);
      line.y.push_back(drawn->predict(n));
    }
    out.fig.series.push_back(line);
  }
  if (lp.found) {
    mix::io::Series m;
    m.title = si == 0 ? "locking point" : "";
    m.x = {lp.n};
    m.y = {lp.percent_gmm};
    m.style = "points";
    m.color = "#000000";
    m.point_type = 6;
    m.line_width = 2.5;
    out.fig.series.push_back(m);
  }
}

void add_specimen(Output& out, mix::io::Document& doc, std::size_t si, const cp::Specimen& s, const Settings& st) {
  // Messages name file:line:field (column) through s.origin, or the file and specimen.
  const cp::Curve c = cp::compute_curve(s);
  nlohmann::json js;
  js["id"] = s.id;
  js["basis"] = c.basis;
  js["correction_factor"] = jnum(c.correction_factor);
  js["points"] = add_points(out, s.id, c);
  doc.preamble.push_back(fmt::format("{}: {}{}", s.id, c.basis,
                                     std::isfinite(c.correction_factor)
                                         ? fmt::format(" (correction factor {:.4f})", c.correction_factor)
                                         : ""));
  const auto k = cp::check_criteria(c, st.criteria);
  js["checks"] = add_criteria(out, s.id, k);
  const auto lp = cp::locking_point(c, st.locking);
  js["locking_point"] = add_locking(out, s.id, lp);
  const auto fitted = cp::fit_models(c, st.kinds);
  nlohmann::json jm;
  const cp::ModelFit* best = add_models(out, s.id, fitted, jm);
  js["models"] = jm;
  // Indices (a model extends the curve where the data stop: the best by AIC).
  js["indices"] = add_indices(out, s.id, cp::densification_indices(c, k.ninitial > 0 ? k.ninitial : 8, best));
  js["predictions"] = add_predictions(out, s.id, c, fitted, st.targets);
  out.jspecimens.push_back(js);
  add_figure_series(out, si, s.id, c, fitted, best, lp, st.kinds.size());
}

// Figure: beside -o when given, else in the current directory; its files in the JSON.
void write_compaction_figure(Output& out, mix::io::Document& doc, const CompactionOptions& o) {
  // The default figure is skipped without gnuplot, the results printed all the same.
  if (o.no_figure || !mix::io::gnuplot_available()) {
    if (!o.no_figure)
      std::cerr << "mixtool: note: gnuplot not found on PATH: figure skipped (install the Debian package "
                   "gnuplot-nox to draw it)\n";
    doc.json["figure"] = nullptr;
    return;
  }
  std::filesystem::path stem;
  if (!o.figure.empty()) {
    stem = o.figure;
  } else {
    std::string base = o.in.file == "-" ? "compaction" : std::filesystem::path(o.in.file).stem().string() + "_compaction";
    std::filesystem::path dir = (o.out.output.empty() || o.out.output == "-")
                                    ? std::filesystem::path(".")
                                    : std::filesystem::path(o.out.output).parent_path();
    stem = dir / base;
  }
  const std::vector<std::string> formats = mix::io::figure_formats(o.figure_formats);
  out.fig.xrange = std::pair{0.8, out.nmax_plot * 1.25};
  const auto files = mix::io::write_figure(out.fig, stem, formats);
  nlohmann::json imgs = nlohmann::json::array();
  for (const auto& p : files.images) imgs.push_back(p.string());
  doc.json["figure"] = {{"script", files.script.string()}, {"data", files.data.string()}, {"images", imgs}};
  std::string list;
  for (const auto& p : files.images) list += (list.empty() ? "" : ", ") + p.string();
  doc.notes.push_back(fmt::format("figure: {} (gnuplot script {})", list, files.script.string()));
}

void run(const CompactionOptions& o) {
  const Settings st = parse_settings(o);
  if (o.figure_asked && !o.no_figure) mix::io::require_gnuplot(o.figure.empty() ? "--figure-format" : "--figure");
  auto L = load(o);
  mix::io::Document doc;
  doc.preamble.push_back(fmt::format("mixtool compaction: {} ({} specimen{})", L.source, L.specimens.size(),
                                     L.specimens.size() == 1 ? "" : "s"));
  Output out = make_output(st);
  for (std::size_t si = 0; si < L.specimens.size(); ++si) add_specimen(out, doc, si, L.specimens[si], st);

  const auto& lc = out.last_criteria;
  const auto& lvl = lc.level;
  out.checks.title = fmt::format("Superpave criteria ({}, design traffic {} million ESALs; Ninitial {}, Ndesign {}, "
                                 "Nmaximum {})",
                                 lc.table, lvl.traffic_text, lc.ninitial, lc.ndesign,
                                 lc.nmax ? std::to_string(lc.nmax) : std::string("-"));
  if (!lc.note.empty()) out.checks.notes.push_back(lc.note);
  out.checks.notes.push_back("%Gmm between recorded gyrations is interpolated in log N; Superpave 5 targets 95.0 %Gmm "
                             "(5 % air voids) at Ndesign.");
  out.indices.notes.push_back("CDI: Ninitial to 92 %Gmm; CEI: N = 8 to 92 %Gmm; TDI: 92 to 98 %Gmm; areas above the "
                              "start of each interval (see docs/json/README.md).");
  for (int n : out.ndes_seen)
    out.fig.extra.push_back(fmt::format("set arrow from {0},graph 0 to {0},graph 1 nohead dt 2 lc rgb \"#555555\"\n"
                                        "set label \"N_{{des}} = {0}\" at {0},graph 0.96 right offset -0.5,0 font \",10\"",
                                        n));
  for (double t : st.targets)
    out.fig.extra.push_back(
        fmt::format("set arrow from graph 0,first {0} to graph 1,first {0} nohead dt 3 lc rgb \"#999999\"", t));

  doc.tables = {out.points, out.checks, out.locking, out.indices, out.fits, out.params, out.preds};
  doc.notes = out.notes;
  doc.json = {{"source", L.source},
              {"input", L.heights ? "heights" : "percent_gmm"},
              {"criteria",
               {{"table", lc.table}, {"traffic", lvl.traffic_text}, {"note", lc.note},
                {"ninitial", lc.ninitial}, {"ndesign", lc.ndesign}, {"nmax", lc.nmax},
                {"tolerance", o.tolerance}}},
              {"locking_rule", cp::locking_rule_name(st.locking.rule)},
              {"specimens", out.jspecimens}};
  write_compaction_figure(out, doc, o);
  emit(doc, o.out);
}

}  // namespace

void register_compaction(CLI::App& app) {
  auto o = std::make_shared<CompactionOptions>();
  auto* cmd = add_table_command(
      app, "compaction",
      "Gyratory compaction curves: %Gmm(N), Superpave criteria, locking point, CDI/CEI/TDI, model fits, N to a target",
      o->in, o->out, [o] { run(*o); });
  cmd->add_option("--gmm", o->gmm, "Theoretical maximum specific gravity: one value or ID=value,... per specimen");
  cmd->add_option("--gmb-final", o->gmb_final,
                  "Measured bulk specific gravity after compaction (corrects Gmb(N), AASHTO T 312): value or ID=value,...");
  cmd->add_option("--mass-g", o->mass_g, "Specimen mass in g: value or ID=value,...");
  cmd->add_option("--diameter-mm", o->diameter_mm, "Mould diameter in mm (default 150): value or ID=value,...");
  cmd->add_flag("--use-percent-gmm", o->use_percent, "Use the percent_gmm column even when heights are present");
  cmd->add_option("--ndes", o->ndes, "Design gyrations (default: from the criteria table and traffic)");
  cmd->add_option("--ninitial", o->nini, "Initial gyrations (default: from the table)");
  cmd->add_option("--nmax", o->nmax, "Maximum gyrations (default: from the table)");
  cmd->add_option("--traffic-esals", o->traffic, "Design traffic, million ESALs (selects the criteria row)");
  cmd->add_option("--criteria", o->criteria, "Criteria table: aashto (Table 2.2), nchrp-9-9 (2.1), prowell-brown (2.3)")
      ->capture_default_str();
  cmd->add_option("--tolerance", o->tolerance, "Allowed |%Gmm - target| at Ndesign")->capture_default_str();
  cmd->add_option("--model", o->models, "Curve models: eq44, loglinear, kww, invlog or all (comma list)")
      ->capture_default_str();
  cmd->add_option("--target", o->targets, "Target %Gmm for the predicted gyrations (comma list)")->capture_default_str();
  cmd->add_option("--locking", o->locking,
                  "Locking-point rule: pine (2-2-3, report 2.3; sets of two or more equal heights), pine-strict "
                  "(sets of exactly two), three, two or rate")
      ->capture_default_str();
  cmd->add_option("--height-resolution", o->resolution, "Height resolution for the locking point, mm (0 = detect)")
      ->capture_default_str();
  cmd->add_option("--locking-rate", o->locking_rate, "Height change per gyration for --locking rate, mm")
      ->capture_default_str();
  cmd->add_option("--specimen", o->specimen, "Only these specimens (comma list)");
  auto asked = [o](const std::string&) { o->figure_asked = true; };
  cmd->add_option("--figure", o->figure, "Figure file stem (default: INPUT_compaction beside -o, or here)")->each(asked);
  cmd->add_flag("--no-figure", o->no_figure,
                "Do not write the compaction-curve figure (without gnuplot it is skipped with a note)");
  cmd->add_option("--figure-format", o->figure_formats, "Figure formats: svg, png, pdf (comma list)")
      ->capture_default_str()
      ->each(asked);
}

}  // namespace mixtool
