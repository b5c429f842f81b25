// mixtool volumetrics FILE: volumetric properties of specimens (one row each) from
// any sufficient subset of Gmm, Gmb, Gb, Pb, Gsb, Gse, P0.075; printed one column per
// specimen like the report's Table 5.5, with stated values compared, M 323 criteria
// and, with --target-va, the MS-2 estimates and the regressed-air-voids binder.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <optional>

#include "cli_common.hpp"
#include "mix/error.hpp"
#include "mix/io/output.hpp"
#include "mix/io/volumetrics_table.hpp"
#include "mix/volumetrics.hpp"

namespace mixtool {
namespace {

namespace vol = mix::volumetrics;
using mix::io::Cell;

struct Options {
  InputOptions in;
  OutputOptions out;
  std::optional<double> gb, gsb, p0075, nmas, traffic, target_va;
  bool skip_invalid = false;
  std::string layout = "columns";
  std::string gse_source = "given";
};

struct Columns {
  mix::io::SpecimenColumns index;     // canonical field -> column (io::specimen_column_aliases)
  std::vector<std::size_t> name_cols;  // specimen name, in order of preference
};

Columns map_columns(const mix::io::Table& t) {
  Columns c;
  c.index = mix::io::specimen_columns(t);
  // A non-numeric cell in a volumetric column is an error here (fields in alias order).
  for (const auto& [field, names] : mix::io::specimen_column_aliases())
    if (auto it = c.index.find(field); it != c.index.end()) mix::io::numeric_column(t, t.columns[it->second].name);
  for (const char* n : {"specimen", "sample", "id", "name", "design", "mix", "source"})
    for (std::size_t i = 0; i < t.columns.size(); ++i)
      if (mix::io::iequals(t.columns[i].name, n)) c.name_cols.push_back(i);
  return c;
}

std::string specimen_name(const mix::io::Table& t, const Columns& c, std::size_t r) {
  for (std::size_t i : c.name_cols)
    if (!t.columns[i].is_missing(r) && !t.columns[i].text(r).empty()) return t.columns[i].text(r);
  return fmt::format("line {}", t.line[r]);
}

nlohmann::json q_json(const vol::Quantity& q) { return q.known() ? mix::io::json_number(q.value) : nlohmann::json(); }

struct Row {
  const char* key;    // JSON key
  const char* label;  // table label with unit
  int decimals;
  const vol::Quantity vol::Volumetrics::*member;
};

const std::vector<Row>& rows() {
  static const std::vector<Row> r = {
      {"gmm", "Gmm (sp. gr.)", 3, &vol::Volumetrics::gmm},
      {"gmb", "Gmb (sp. gr.)", 3, &vol::Volumetrics::gmb},
      {"gb", "Gb (sp. gr.)", 3, &vol::Volumetrics::gb},
      {"pb_pct", "Pb, % of mix", 2, &vol::Volumetrics::pb_pct},
      {"gsb", "Gsb (sp. gr.)", 3, &vol::Volumetrics::gsb},
      {"ps_pct", "Ps, % of mix", 2, &vol::Volumetrics::ps_pct},
      {"gse", "Gse (sp. gr.)", 3, &vol::Volumetrics::gse},
      {"pba_pct", "Pba, % of aggregate", 2, &vol::Volumetrics::pba_pct},
      {"pbe_pct", "Pbe, % of mix", 2, &vol::Volumetrics::pbe_pct},
      {"vtm_pct", "VTM (Va), %", 2, &vol::Volumetrics::va_pct},
      {"vma_pct", "VMA, %", 2, &vol::Volumetrics::vma_pct},
      {"vfa_pct", "VFA, %", 2, &vol::Volumetrics::vfa_pct},
      {"percent_gmm", "%Gmm, %", 2, &vol::Volumetrics::percent_gmm},
      {"p0075_pct", "P0.075, % of aggregate", 1, &vol::Volumetrics::p0075_pct},
      {"dust_proportion", "Dust proportion P0.075/Pbe", 2, &vol::Volumetrics::dust_proportion},
  };
  return r;
}

Cell quantity_cell(const vol::Quantity& q, int decimals) {
  if (!q.known()) return Cell("-");
  Cell c = Cell::fixed(q.value, decimals);
  if (q.origin == vol::Origin::given) c.text += "*";
  return c;
}

// Gmm at the estimated binder content, Gse held constant (MS-2).
std::optional<double> estimate_gmm(const vol::Volumetrics& v, const vol::Estimate& e) {
  if (!v.gse.known() || !v.gb.known()) return std::nullopt;
  return vol::max_specific_gravity(v.gse.value, e.pb_pct, v.gb.value);
}

// Options are checked whether or not a row needs them: a bad value is a typo to report.
void check_options(const Options& o) {
  if (o.gse_source != "given" && o.gse_source != "gmm")
    throw mix::InputError(fmt::format("--gse-source must be 'given' or 'gmm', not '{}'", o.gse_source));
  if (o.gb)
    if (auto p = vol::gravity_problem(*o.gb, "--gb", "an asphalt binder", vol::binder_gravity_min, vol::binder_gravity_max))
      throw mix::InputError(*p);
  if (o.gsb)
    if (auto p = vol::gravity_problem(*o.gsb, "--gsb", "an aggregate")) throw mix::InputError(*p);
  if (o.p0075 && !(*o.p0075 >= 0 && *o.p0075 <= 100))
    throw mix::InputError(fmt::format("--p200 {} is outside 0-100 % (aggregate passing 0.075 mm)", *o.p0075));
  if (o.traffic && !(*o.traffic >= 0 && *o.traffic < 1e6))
    throw mix::InputError(fmt::format("--traffic {}: design traffic must be a number of million ESALs >= 0", *o.traffic));
  if (o.nmas && !(*o.nmas > 0 && *o.nmas <= 100))
    throw mix::InputError(fmt::format("--nmas {}: the nominal maximum aggregate size must be in (0, 100] mm", *o.nmas));
  if (o.target_va && !(*o.target_va > 0 && *o.target_va < 100))
    throw mix::InputError(fmt::format("--target-va {}: target air voids must be in (0, 100) %", *o.target_va));
}

// One analysed specimen: its volumetrics, criteria and estimates at the target voids.
struct Specimen {
  vol::Volumetrics v;
  std::size_t row;
  std::vector<vol::Criterion> criteria;
  std::optional<vol::Estimate> estimate;
  std::optional<vol::RegressedDesign> regressed;
};

// The analysed specimens, and those left out by --skip-invalid (notes and JSON).
struct Analysed {
  std::vector<Specimen> specimens;
  nlohmann::json skipped = nlohmann::json::array();
  std::vector<std::string> skipped_notes;
};

// Checks that the file has a volumetric column at all.
void require_volumetric_column(const mix::io::Table& t, const Columns& cols) {
  bool any_input = false;
  for (const char* f : {"gmm", "gmb", "pb_pct", "gsb", "gse", "vma_pct", "vtm_pct"}) any_input |= cols.index.count(f) > 0;
  if (!any_input) {
    std::string names;
    for (const auto& n : t.names()) names += (names.empty() ? "" : ", ") + n;
    throw mix::InputError(fmt::format("{}: no volumetric column (gmm, gmb, gb, pb_pct, gsb, gse, p200_pct, ...; "
                                      "columns: {})",
                                      t.source, names));
  }
}

// Every row analysed: inputs checked (named by cell or option), defaults from the
// command line, criteria and the estimates at --target-va.
Analysed analyse_rows(const mix::io::Table& t, const Columns& cols, const Options& o) {
  Analysed out;
  auto& specimens = out.specimens;
  auto& skipped = out.skipped;
  auto& skipped_notes = out.skipped_notes;

  for (std::size_t r = 0; r < t.rows(); ++r) {
    vol::SpecimenInput in = mix::io::specimen_input(t, cols.index, r);
    in.name = specimen_name(t, cols, r);
    in.gse_from_gmm_first = o.gse_source == "gmm";
    // Defaults from the command line fill only the rows without a value.
    if (!in.gb && o.gb) in.gb = o.gb;
    if (!in.gsb && o.gsb) in.gsb = o.gsb;
    if (!in.p0075_pct && o.p0075) in.p0075_pct = o.p0075;

    const auto problems = vol::check_inputs(in);
    if (!problems.empty()) {
      const auto& p = problems.front();
      auto it = cols.index.find(p.field);
      const std::string where = it != cols.index.end() && !t.columns[it->second].is_missing(r)
                                    ? t.where(r, it->second)
                                    : fmt::format("{}:{} (--{})", t.source, t.line[r],
                                                  p.field == "p0075_pct" ? std::string("p200") : p.field);
      const std::string message = fmt::format("{}: specimen '{}': {}", where, in.name, p.message);
      if (!o.skip_invalid) throw mix::InputError(message);
      std::cerr << "mixtool: skipped: " << mix::io::printable(message) << '\n';
      skipped_notes.push_back(fmt::format("Skipped specimen '{}' (line {}): {}", in.name, t.line[r], p.message));
      skipped.push_back({{"name", in.name}, {"line", t.line[r]}, {"field", p.field}, {"message", p.message}});
      continue;
    }
    Specimen s;
    s.row = r;
    s.v = vol::analyse(in);
    bool computed = false;
    for (const auto& row : rows()) computed |= (s.v.*row.member).origin == vol::Origin::computed;
    if (!computed)
      throw mix::InputError(fmt::format("{}:{}: specimen '{}': nothing can be computed from the values given "
                                        "(e.g. give Gmm and Gmb for the air voids, or Gmb, Gsb and Pb for VMA)",
                                        t.source, t.line[r], in.name));
    // The row's value, else the command line's.
    auto row_or = [&](const char* field, const std::optional<double>& fallback) {
      const auto v = mix::io::specimen_cell(t, cols.index, field, r);
      return v ? v : fallback;
    };
    const auto nmas = row_or("nmas_mm", o.nmas);
    const auto traffic = row_or("traffic_million_esals", o.traffic);
    s.criteria = vol::check_criteria(s.v, nmas, traffic);
    if (o.target_va && s.v.pb_pct.known() && s.v.va_pct.known() && s.v.vma_pct.known()) {
      vol::Trial trial;
      trial.pb_pct = s.v.pb_pct.value;
      trial.va_pct = s.v.va_pct.value;
      trial.vma_pct = s.v.vma_pct.value;
      if (s.v.gb.known()) trial.gb = s.v.gb.value;
      if (s.v.gse.known()) trial.gse = s.v.gse.value;
      if (s.v.gsb.known()) trial.gsb = s.v.gsb.value;
      if (s.v.p0075_pct.known()) trial.p0075_pct = s.v.p0075_pct.value;
      s.estimate = vol::estimate_at_air_voids(trial, *o.target_va);
      if (s.v.gmm.known() && s.v.gmb.known() && s.v.gb.known() && *o.target_va <= s.v.va_pct.value)
        s.regressed = vol::regressed_air_voids(s.v.pb_pct.value, s.v.gmm.value, s.v.gmb.value, s.v.gb.value,
                                               *o.target_va,
                                               s.v.gsb.known() ? std::optional<double>(s.v.gsb.value) : std::nullopt);
    }
    specimens.push_back(std::move(s));
  }
  if (specimens.empty()) throw mix::InputError(fmt::format("{}: no valid specimen left", t.source));
  return out;
}

// Main table: one column per specimen (Table 5.5), or one row per specimen.
mix::io::TextTable main_table(const mix::io::Table& t, const std::vector<Specimen>& specimens, const Options& o) {
  mix::io::TextTable main;
  main.title = fmt::format("Volumetric properties ({})", t.source);
  main.id = "volumetrics";
  std::vector<const Row*> shown;
  for (const auto& row : rows()) {
    bool any = false;
    for (const auto& s : specimens) any |= (s.v.*row.member).known();
    if (any) shown.push_back(&row);
  }
  bool any_given = false;
  if (o.layout == "rows") {
    main.header.push_back("specimen");
    for (const Row* row : shown) main.header.push_back(row->label);
    for (const auto& s : specimens) {
      std::vector<Cell> line{Cell(s.v.name)};
      for (const Row* row : shown) {
        line.push_back(quantity_cell(s.v.*row->member, row->decimals));
        any_given |= (s.v.*row->member).origin == vol::Origin::given;
      }
      main.rows.push_back(std::move(line));
    }
  } else if (o.layout == "columns") {
    main.header.push_back("Specimen ID");
    for (const auto& s : specimens) main.header.push_back(s.v.name);
    for (const Row* row : shown) {
      std::vector<Cell> line{Cell(row->label)};
      for (const auto& s : specimens) {
        line.push_back(quantity_cell(s.v.*row->member, row->decimals));
        any_given |= (s.v.*row->member).origin == vol::Origin::given;
      }
      main.rows.push_back(std::move(line));
    }
  } else {
    throw mix::InputError(fmt::format("--layout must be 'columns' or 'rows', not '{}'", o.layout));
  }
  if (any_given) main.notes.push_back("* as stated in the file: not computable from the inputs given");
  main.notes.push_back("Specific gravities are dimensionless (water = 1). Relations: MS-2 / AASHTO R 35 "
                       "(Ps = 100 - Pb; Gse = Ps/(100/Gmm - Pb/Gb); Pba = 100 Gb (Gse - Gsb)/(Gsb Gse); "
                       "Pbe = Pb - Pba Ps/100; Va = 100 (Gmm - Gmb)/Gmm; VMA = 100 - Gmb Ps/Gsb; "
                       "VFA = 100 (VMA - Va)/VMA).");
  for (const auto& s : specimens)
    for (const auto& d : s.v.discrepancies)
      main.notes.push_back(fmt::format("{}: {} stated {} but {} from {}", s.v.name, d.field, d.given,
                                       fmt::format("{:.4g}", d.computed), d.basis));
  return main;
}

// The M 323 criteria, when any specimen has them.
std::optional<mix::io::TextTable> criteria_table(const std::vector<Specimen>& specimens) {
  bool any_criteria = false;
  for (const auto& s : specimens) any_criteria |= !s.criteria.empty();
  if (!any_criteria) return std::nullopt;
  mix::io::TextTable ct;
  ct.title = "Volumetric criteria (AASHTO M 323)";
  ct.id = "volumetrics_criteria";
  ct.header = {"Specimen", "Criterion", "Value", "Min", "Max", "Result"};
  for (const auto& s : specimens)
    for (const auto& c : s.criteria) {
      const int dec = c.name == "dust_proportion" ? 2 : 1;
      ct.rows.push_back({Cell(s.v.name), Cell(c.name), Cell::fixed(c.value, dec),
                         c.min ? Cell::fixed(*c.min, dec) : Cell("-"), c.max ? Cell::fixed(*c.max, dec) : Cell("-"),
                         Cell(c.pass ? "pass" : "FAIL")});
    }
  return ct;
}

// Estimates at the target air voids (--target-va).
mix::io::TextTable estimate_table(const std::vector<Specimen>& specimens, const Options& o) {
  mix::io::TextTable et;
  et.title = fmt::format("Estimated at Va = {} % (MS-2 relations) and regressed air voids", *o.target_va);
  et.id = "volumetrics_estimate";
  et.header = {"Specimen",   "Pb est, %", "Gmm at Pb est", "VMA est, %",      "VFA est, %",
               "Pbe est, %", "DP est",    "Regressed Pb, %", "Added binder, %"};
  for (const auto& s : specimens) {
    if (!s.estimate) {
      et.rows.push_back({Cell(s.v.name), "-", "-", "-", "-", "-", "-", "-", "-"});
      continue;
    }
    const auto& e = *s.estimate;
    const auto gmm = estimate_gmm(s.v, e);
    et.rows.push_back({Cell(s.v.name), Cell::fixed(e.pb_pct, 2), gmm ? Cell::fixed(*gmm, 3) : Cell("-"),
                       Cell::fixed(e.vma_pct, 2), Cell::fixed(e.vfa_pct, 2),
                       e.pbe_pct ? Cell::fixed(*e.pbe_pct, 2) : Cell("-"),
                       e.dust_proportion ? Cell::fixed(*e.dust_proportion, 2) : Cell("-"),
                       s.regressed ? Cell::fixed(s.regressed->pb_pct, 2) : Cell("-"),
                       s.regressed ? Cell::fixed(s.regressed->added_binder_pct, 2) : Cell("-")});
  }
  et.notes.push_back("Pb est = Pb + 0.4 (Va - Va,target); VMA est = VMA + C (Va,target - Va), C = 0.1 below the "
                     "target, 0.2 at or above it (MS-2). Regressed: binder added at constant VMA fills the voids "
                     "down to the target (only for Va >= target).");
  return et;
}

nlohmann::json specimens_json(const mix::io::Table& t, const std::vector<Specimen>& specimens) {
  nlohmann::json js = nlohmann::json::array();
  for (const auto& s : specimens) {
    nlohmann::json values = nlohmann::json::object(), origins = nlohmann::json::object();
    for (const auto& row : rows()) {
      values[row.key] = q_json(s.v.*row.member);
      origins[row.key] = vol::origin_name((s.v.*row.member).origin);
    }
    nlohmann::json disc = nlohmann::json::array();
    for (const auto& d : s.v.discrepancies)
      disc.push_back({{"field", d.field}, {"given", d.given}, {"computed", d.computed}, {"basis", d.basis}});
    nlohmann::json crit = nlohmann::json::array();
    for (const auto& c : s.criteria)
      crit.push_back({{"name", c.name},
                      {"value", c.value},
                      {"min", c.min ? nlohmann::json(*c.min) : nlohmann::json()},
                      {"max", c.max ? nlohmann::json(*c.max) : nlohmann::json()},
                      {"pass", c.pass}});
    nlohmann::json j = {{"name", s.v.name},
                        {"line", t.line[s.row]},
                        {"values", values},
                        {"origins", origins},
                        {"gse_from_gmm", s.v.gse_from_gmm ? nlohmann::json(*s.v.gse_from_gmm) : nlohmann::json()},
                        {"discrepancies", disc},
                        {"criteria", crit}};
    if (s.estimate) {
      const auto& e = *s.estimate;
      auto opt = [](const std::optional<double>& v) { return v ? mix::io::json_number(*v) : nlohmann::json(); };
      j["estimate"] = {{"target_va_pct", e.target_va_pct},      {"pb_pct", e.pb_pct},
                       {"gmm", opt(estimate_gmm(s.v, e))},
                       {"vma_pct", e.vma_pct},                  {"vfa_pct", e.vfa_pct},
                       {"pbe_pct", opt(e.pbe_pct)},             {"dust_proportion", opt(e.dust_proportion)},
                       {"percent_gmm_nini", opt(e.percent_gmm_nini)}};
    }
    if (s.regressed) {
      const auto& g = *s.regressed;
      j["regressed"] = {{"pb_pct", g.pb_pct}, {"added_binder_pct", g.added_binder_pct},
                        {"gmb", g.gmb},       {"gmm", g.gmm},
                        {"va_pct", g.va_pct}, {"vma_pct", mix::io::json_number(g.vma_pct)},
                        {"vfa_pct", mix::io::json_number(g.vfa_pct)}};
    }
    js.push_back(std::move(j));
  }
  return js;
}

void run(const Options& o) {
  check_options(o);
  const auto t = load_table(o.in);
  const Columns cols = map_columns(t);
  require_volumetric_column(t, cols);
  const Analysed a = analyse_rows(t, cols, o);

  mix::io::Document doc;
  doc.tables.push_back(main_table(t, a.specimens, o));
  if (auto ct = criteria_table(a.specimens)) doc.tables.push_back(std::move(*ct));
  if (o.target_va) doc.tables.push_back(estimate_table(a.specimens, o));
  for (const auto& n : a.skipped_notes) doc.notes.push_back(n);
  doc.json = {{"command", "volumetrics"}, {"source", t.source}, {"specimens", specimens_json(t, a.specimens)},
              {"skipped", a.skipped}};
  emit(doc, o.out);
}

}  // namespace

void register_volumetrics(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = add_table_command(
      app, "volumetrics",
      "Volumetric properties per specimen (Gse, Pba, Pbe, VTM, VMA, VFA, %Gmm, dust proportion) from any sufficient "
      "subset of gmm, gmb, gb, pb_pct, gsb, gse, p200_pct; printed like the report's Table 5.5",
      o->in, o->out, [o] { run(*o); });
  cmd->add_option("--gb", o->gb, "Binder specific gravity for rows without a gb value");
  cmd->add_option("--gsb", o->gsb, "Aggregate bulk specific gravity for rows without a gsb value");
  cmd->add_option("--p200", o->p0075, "Aggregate passing 0.075 mm, % (for the dust proportion), for rows without one");
  cmd->add_option("--nmas", o->nmas, "Nominal maximum aggregate size, mm, for the VMA and VFA criteria");
  cmd->add_option("--traffic", o->traffic, "Design traffic, million ESALs, for the VFA criterion");
  cmd->add_option("--target-va", o->target_va,
                  "Target air voids, %: MS-2 estimates at that Va and the regressed-air-voids binder content");
  cmd->add_flag("--skip-invalid", o->skip_invalid,
                "Skip specimens whose inputs cannot be physical (reported on stderr and under the tables)");
  cmd->add_option("--gse-source", o->gse_source,
                  "given: a gse value is used as measured; gmm: Gse from Gmm, Pb, Gb where they are known (the given "
                  "gse is then only compared)")
      ->capture_default_str();
  cmd->add_option("--layout", o->layout, "columns: one column per specimen (Table 5.5); rows: one row per specimen")
      ->capture_default_str();
}

}  // namespace mixtool
