// mixtool blend STOCKPILES.csv: check given proportions (--proportions) and/or find
// the proportions closest to a target gradation (--target) or to the M 323
// control-point band (--band) by constrained least squares.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "cli_common.hpp"
#include "mix/blend.hpp"
#include "mix/error.hpp"
#include "mix/gradation.hpp"
#include "mix/io/gradation_table.hpp"
#include "mix/volumetrics.hpp"

namespace mixtool {
namespace {

namespace gr = mix::gradation;
namespace bl = mix::blend;
using mix::io::Cell;

struct Options {
  InputOptions in;
  OutputOptions out;
  std::string group, proportions, target, target_group, bounds, weights;
  bool band = false;
  std::optional<double> nmas;
};

double parse_number(const std::string& s, const std::string& what) {
  try {
    std::size_t used = 0;
    double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw mix::InputError(fmt::format("{}: '{}' is not a number", what, s));
  }
}

mix::io::GradationSet load_gradations(const std::string& path, const InputOptions& in, const std::string& group) {
  const std::string text = mix::io::read_file(path);
  const std::string source = path == "-" ? std::string("<stdin>") : path;
  return mix::io::gradations_from_table(mix::io::read_csv(text, source, csv_options(in)), group);
}

struct Evaluated {
  std::string name;
  bl::Result result;
  std::vector<gr::ControlCheck> control;
  std::optional<double> gsb, gsa;
};

std::optional<double> combined_gravity(const std::vector<std::optional<double>>& g, const std::vector<double>& p) {
  std::vector<double> gv;
  for (const auto& x : g) {
    if (!x) return std::nullopt;
    gv.push_back(*x);
  }
  return mix::volumetrics::combined_specific_gravity(p, gv);
}

// The request is one of: check --proportions, optimise to --target or --band, or both.
void check_request(const Options& o) {
  if (o.proportions.empty() && o.target.empty() && !o.band)
    throw mix::InputError("blend: give --proportions to check a blend, or --target FILE / --band to optimise one");
  if (!o.target.empty() && o.band) throw mix::InputError("blend: --target and --band are alternatives; give one");
  if (o.band && !o.nmas) throw mix::InputError("blend: --band needs --nmas (the control points depend on the NMAS)");
}

// The target of the optimisation: the sieves of a gradation (--target, --target-group)
// or the control-point band (--band --nmas), with --weights applied; empty without one.
struct TargetSpec {
  std::vector<bl::Target> targets;
  std::string name;
};

TargetSpec load_target(const Options& o) {
  TargetSpec spec;
  auto& targets = spec.targets;
  auto& target_name = spec.name;
  if (!o.target.empty()) {
    auto ts = load_gradations(o.target, o.in, "");
    std::size_t k = 0;
    if (!o.target_group.empty()) {
      auto it = std::find_if(ts.gradations.begin(), ts.gradations.end(),
                             [&](const gr::Gradation& g) { return g.name == o.target_group; });
      if (it == ts.gradations.end()) {
        std::string names;
        for (const auto& g : ts.gradations) names += (names.empty() ? "" : ", ") + g.name;
        throw mix::InputError(fmt::format("{}: no gradation '{}' (gradations: {})", o.target, o.target_group, names));
      }
      k = static_cast<std::size_t>(it - ts.gradations.begin());
    } else if (ts.gradations.size() > 1) {
      std::string names;
      for (const auto& g : ts.gradations) names += (names.empty() ? "" : ", ") + g.name;
      throw mix::InputError(
          fmt::format("{}: {} gradations ({}); choose one with --target-group", o.target, ts.gradations.size(), names));
    }
    target_name = ts.gradations[k].name;
    targets = bl::point_targets(ts.gradations[k], ts.weights[k]);
  } else if (o.band) {
    targets = bl::band_targets(*o.nmas);
    target_name = fmt::format("M 323 control points, {:g} mm NMAS", *o.nmas);
  }
  // --weights SIZE:W,... overrides the target weights sieve by sieve.
  for (const auto& item : split_list(o.weights)) {
    auto colon = item.rfind(':');
    if (colon == std::string::npos)
      throw mix::InputError(fmt::format("--weights: '{}' is not SIEVE:WEIGHT (e.g. 0.075:4 or #200:4)", item));
    const double d = gr::parse_sieve(item.substr(0, colon));
    const double w = parse_number(item.substr(colon + 1), "--weights");
    if (w < 0) throw mix::InputError(fmt::format("--weights: weight {} of sieve {} is negative", w, d));
    auto it = std::find_if(targets.begin(), targets.end(), [&](const bl::Target& t) { return gr::same_sieve(t.size_mm, d); });
    if (it == targets.end()) throw mix::InputError(fmt::format("--weights: the target has no {:g} mm sieve", d));
    it->weight = w;
  }
  return spec;
}

// --bounds NAME:LO:HI,... (LO or HI may be empty): one range per stockpile, or none.
std::vector<bl::Bounds> parse_bounds(const std::vector<gr::Gradation>& piles, const Options& o) {
  std::vector<bl::Bounds> bounds;
  if (!o.bounds.empty()) {
    bounds.assign(piles.size(), bl::Bounds{});
    for (const auto& item : split_list(o.bounds)) {
      auto c2 = item.rfind(':');
      auto c1 = c2 == std::string::npos || c2 == 0 ? std::string::npos : item.rfind(':', c2 - 1);
      if (c1 == std::string::npos)
        throw mix::InputError(fmt::format("--bounds: '{}' is not STOCKPILE:LOW:HIGH (e.g. rock_fines:20:50)", item));
      const std::string name = item.substr(0, c1), lo = item.substr(c1 + 1, c2 - c1 - 1), hi = item.substr(c2 + 1);
      auto it = std::find_if(piles.begin(), piles.end(), [&](const gr::Gradation& g) { return g.name == name; });
      if (it == piles.end()) {
        std::string names;
        for (const auto& g : piles) names += (names.empty() ? "" : ", ") + g.name;
        throw mix::InputError(fmt::format("--bounds: no stockpile '{}' (stockpiles: {})", name, names));
      }
      auto& b = bounds[static_cast<std::size_t>(it - piles.begin())];
      if (!lo.empty()) b.lower_pct = parse_number(lo, "--bounds");
      if (!hi.empty()) b.upper_pct = parse_number(hi, "--bounds");
      if (b.lower_pct < 0 || b.upper_pct > 100 || b.lower_pct > b.upper_pct)
        throw mix::InputError(fmt::format("--bounds: {}-{} % for '{}' is not a range within 0-100 %", b.lower_pct,
                                          b.upper_pct, name));
    }
  }
  return bounds;
}

// The optimised and/or the given blend, with the control points judged at --nmas (else
// the NMAS of the first blend) and the combined gravities.
struct Blends {
  std::vector<Evaluated> blends;
  std::optional<double> nmas;
};

Blends evaluate_blends(const mix::io::GradationSet& set, const std::vector<bl::Target>& targets,
                       const std::vector<bl::Bounds>& bounds, const Options& o) {
  const auto& piles = set.gradations;
  Blends out;
  auto& blends = out.blends;
  if (!targets.empty()) {
    Evaluated e;
    e.name = "optimised";
    e.result = bl::optimise(piles, targets, bounds);
    blends.push_back(std::move(e));
  }
  if (!o.proportions.empty()) {
    std::vector<double> p;
    for (const auto& s : split_list(o.proportions)) p.push_back(parse_number(s, "--proportions"));
    if (p.size() != piles.size()) {
      std::string names;
      for (const auto& g : piles) names += (names.empty() ? "" : ", ") + g.name;
      throw mix::InputError(
          fmt::format("--proportions: {} values for {} stockpiles ({})", p.size(), piles.size(), names));
    }
    Evaluated e;
    e.name = "given";
    try {
      e.result = bl::evaluate(piles, targets, p);
    } catch (const mix::InputError& err) {
      throw mix::InputError(fmt::format("--proportions: {}", err.what()));
    }
    blends.push_back(std::move(e));
  }
  // Control points: --nmas, else the NMAS of the first blend.
  auto& nmas = out.nmas;
  nmas = o.nmas;
  if (!nmas) {
    try {
      nmas = gr::nominal_maximum_size(blends.front().result.combined);
    } catch (const mix::InputError&) {
    }
  }
  for (auto& e : blends) {
    if (nmas) e.control = gr::check_control_points(e.result.combined, *nmas);
    e.gsb = combined_gravity(set.gsb, e.result.proportions_pct);
    e.gsa = combined_gravity(set.gsa, e.result.proportions_pct);
  }
  return out;
}

mix::io::TextTable proportions_table(const std::vector<gr::Gradation>& piles, const std::vector<bl::Bounds>& bounds,
                                     const std::vector<Evaluated>& blends, const std::string& source) {
  mix::io::TextTable pt;
  pt.title = fmt::format("Blend proportions ({})", source);
  pt.id = "blend_proportions";
  pt.header = {"Stockpile"};
  if (!bounds.empty()) pt.header.push_back("Bounds, %");
  for (const auto& e : blends) pt.header.push_back(e.name + ", %");
  for (std::size_t j = 0; j < piles.size(); ++j) {
    std::vector<Cell> row{Cell(piles[j].name)};
    if (!bounds.empty()) row.push_back(Cell(fmt::format("{:g}-{:g}", bounds[j].lower_pct, bounds[j].upper_pct)));
    for (const auto& e : blends) row.push_back(Cell::fixed(e.result.proportions_pct[j], 1));
    pt.rows.push_back(std::move(row));
  }
  return pt;
}

// Combined gradation and deviations.
mix::io::TextTable gradation_table(const std::vector<bl::Target>& targets, const std::vector<Evaluated>& blends,
                                   bool band_target) {
  mix::io::TextTable ct;
  ct.title = "Combined gradation, % passing";
  ct.id = "blend_gradation";
  ct.header = {"Sieve", "Size, mm"};
  if (!targets.empty()) {
    if (band_target) {
      ct.header.push_back("Band min, %");
      ct.header.push_back("Band max, %");
    } else {
      ct.header.push_back("Target, %");
    }
  }
  for (const auto& e : blends) {
    ct.header.push_back(e.name + ", %");
    if (!targets.empty()) ct.header.push_back(e.name + " - target, %");
  }
  const auto& sizes = blends.front().result.combined.size_mm;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const double d = sizes[i];
    std::vector<Cell> row{Cell(gr::sieve_label(d)), Cell::sig(d, 4)};
    row[1].text = fmt::format("{:g}", d);
    auto t = std::find_if(targets.begin(), targets.end(), [&](const bl::Target& x) { return gr::same_sieve(x.size_mm, d); });
    if (!targets.empty()) {
      if (band_target) {
        row.push_back(t == targets.end() ? Cell("") : Cell::fixed(t->low_pct, 0));
        row.push_back(t == targets.end() ? Cell("") : Cell::fixed(t->high_pct, 0));
      } else {
        row.push_back(t == targets.end() ? Cell("-") : Cell::fixed(t->low_pct, 1));
      }
    }
    for (const auto& e : blends) {
      const double c = e.result.combined.percent_passing[i];
      row.push_back(Cell::fixed(c, 1));
      if (!targets.empty())
        row.push_back(t == targets.end() ? Cell("-") : Cell::fixed(c - std::clamp(c, t->low_pct, t->high_pct), 2));
    }
    ct.rows.push_back(std::move(row));
  }
  if (!blends.front().result.unused_sieves_mm.empty()) {
    std::string s;
    for (double d : blends.front().result.unused_sieves_mm) s += (s.empty() ? "" : ", ") + fmt::format("{:g}", d);
    ct.notes.push_back(fmt::format("Target sieves not listed by every stockpile, left out: {} mm", s));
  }
  return ct;
}

mix::io::TextTable summary_table(const std::vector<bl::Target>& targets, const Blends& b, bool band_target) {
  const auto& blends = b.blends;
  const auto& nmas = b.nmas;
  mix::io::TextTable st;
  st.title = "Blend summary";
  st.id = "blend_summary";
  st.header = {"Quantity"};
  for (const auto& e : blends) st.header.push_back(e.name);
  auto add_row = [&](const std::string& label, const std::function<Cell(const Evaluated&)>& f) {
    std::vector<Cell> row{Cell(label)};
    for (const auto& e : blends) row.push_back(f(e));
    st.rows.push_back(std::move(row));
  };
  if (!targets.empty())
    add_row(band_target ? "Weighted SS outside the band, %^2" : "Weighted sum of squares, %^2",
            [](const Evaluated& e) { return Cell::fixed(e.result.weighted_sse, 3); });
  if (nmas)
    add_row(fmt::format("Control points ({:g} mm NMAS)", *nmas), [](const Evaluated& e) {
      std::string failed, unlisted;
      for (const auto& c : e.control) {
        if (!c.passing) unlisted += (unlisted.empty() ? "" : " ") + fmt::format("{:g}", c.point.size_mm);
        else if (!c.pass) failed += (failed.empty() ? "" : " ") + fmt::format("{:g}", c.point.size_mm);
      }
      std::string text = failed.empty() ? std::string("pass") : "FAIL at " + failed + " mm";
      if (!unlisted.empty()) text += "; not listed: " + unlisted + " mm";
      return Cell(text);
    });
  if (std::any_of(blends.begin(), blends.end(), [](const Evaluated& e) { return e.gsb.has_value(); }))
    add_row("Combined Gsb", [](const Evaluated& e) { return e.gsb ? Cell::fixed(*e.gsb, 3) : Cell("-"); });
  if (std::any_of(blends.begin(), blends.end(), [](const Evaluated& e) { return e.gsa.has_value(); }))
    add_row("Combined Gsa", [](const Evaluated& e) { return e.gsa ? Cell::fixed(*e.gsa, 3) : Cell("-"); });
  if (!targets.empty())
    st.notes.push_back("Optimised by constrained least squares (active-set QP): proportions >= 0, within bounds, "
                       "summing to 100 %.");
  return st;
}

nlohmann::json blend_json(const std::vector<gr::Gradation>& piles, const TargetSpec& target, const Blends& b,
                          const std::string& source, bool band_target) {
  const auto& targets = target.targets;
  const auto& target_name = target.name;
  const auto& blends = b.blends;
  const auto& nmas = b.nmas;
  auto opt = [](const std::optional<double>& v) { return v ? mix::io::json_number(*v) : nlohmann::json(); };
  nlohmann::json names = nlohmann::json::array();
  for (const auto& g : piles) names.push_back(g.name);
  nlohmann::json jt;
  if (!targets.empty()) {
    nlohmann::json ts = nlohmann::json::array();
    for (const auto& t : targets)
      ts.push_back({{"size_mm", t.size_mm}, {"low_pct", t.low_pct}, {"high_pct", t.high_pct}, {"weight", t.weight}});
    jt = {{"name", target_name}, {"kind", band_target ? "band" : "gradation"}, {"sieves", ts}};
  }
  nlohmann::json jb = nlohmann::json::array();
  for (const auto& e : blends) {
    nlohmann::json dev = nlohmann::json::array(), cps = nlohmann::json::array();
    for (std::size_t i = 0; i < e.result.combined.size_mm.size(); ++i) {
      const double d = e.result.combined.size_mm[i], c = e.result.combined.percent_passing[i];
      auto t = std::find_if(targets.begin(), targets.end(), [&](const bl::Target& x) { return gr::same_sieve(x.size_mm, d); });
      dev.push_back(t == targets.end() ? nlohmann::json() : nlohmann::json(c - std::clamp(c, t->low_pct, t->high_pct)));
    }
    for (const auto& c : e.control)
      cps.push_back({{"size_mm", c.point.size_mm},
                     {"min_pct", opt(c.point.min_pct)},
                     {"max_pct", opt(c.point.max_pct)},
                     {"passing_pct", opt(c.passing)},
                     {"pass", c.passing ? nlohmann::json(c.pass) : nlohmann::json()}});
    const auto verdict = gr::control_points_pass(e.control);
    jb.push_back({{"name", e.name},
                  {"proportions_pct", e.result.proportions_pct},
                  {"sieves_mm", e.result.combined.size_mm},
                  {"combined_pct", e.result.combined.percent_passing},
                  {"deviation_pct", dev},
                  {"weighted_sse", targets.empty() ? nlohmann::json() : nlohmann::json(e.result.weighted_sse)},
                  {"control_points", cps},
                  {"control_points_pass", verdict ? nlohmann::json(*verdict) : nlohmann::json()},
                  {"combined_gsb", opt(e.gsb)},
                  {"combined_gsa", opt(e.gsa)},
                  {"iterations", e.name == "optimised" ? nlohmann::json(e.result.iterations) : nlohmann::json()}});
  }
  return {{"command", "blend"},
              {"source", source},
              {"stockpiles", names},
              {"control_nmas_mm", opt(nmas)},
              {"target", jt},
              {"blends", jb}};
}

void run(const Options& o) {
  check_request(o);
  const auto set = load_gradations(o.in.file, o.in, o.group);
  const auto& piles = set.gradations;
  const std::string source = o.in.file == "-" ? std::string("<stdin>") : o.in.file;
  const TargetSpec target = load_target(o);
  const auto bounds = parse_bounds(piles, o);
  const Blends b = evaluate_blends(set, target.targets, bounds, o);

  mix::io::Document doc;
  if (!target.name.empty()) doc.preamble.push_back(fmt::format("Target: {}", target.name));
  doc.tables.push_back(proportions_table(piles, bounds, b.blends, source));
  doc.tables.push_back(gradation_table(target.targets, b.blends, o.band));
  doc.tables.push_back(summary_table(target.targets, b, o.band));
  doc.json = blend_json(piles, target, b, source, o.band);
  emit(doc, o.out);
}

}  // namespace

void register_blend(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = add_table_command(
      app, "blend",
      "Combined gradation of stockpiles: check --proportions, or optimise them towards --target FILE or the M 323 "
      "--band by constrained least squares",
      o->in, o->out, [o] { run(*o); });
  cmd->add_option("--group", o->group, "Column naming the stockpile of each row (default: stockpile, ...)");
  cmd->add_option("--proportions", o->proportions, "Proportions to check, % in file order, e.g. 11,12,39,38");
  cmd->add_option("--target", o->target, "Target gradation CSV (sieve/sieve_mm, percent_passing[, weight])");
  cmd->add_option("--target-group", o->target_group, "Gradation to use when the target file holds several");
  cmd->add_flag("--band", o->band, "Optimise towards the M 323 control-point band of --nmas");
  cmd->add_option("--nmas", o->nmas, "NMAS, mm, for the control points (default: NMAS of the blend)");
  cmd->add_option("--bounds", o->bounds, "Per-stockpile bounds, % : NAME:LOW:HIGH,... (e.g. rock_fines:20:50)");
  cmd->add_option("--weights", o->weights, "Per-sieve weights SIEVE:WEIGHT,... (e.g. 0.075:4,#8:2)");
}

}  // namespace mixtool
