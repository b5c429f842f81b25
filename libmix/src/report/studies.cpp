// The studies of a project file (docs/project-file.md): each reads its CSV, calls
// the library functions the subcommands call (one_way_anova, tukey_hsd,
// correlation_matrix, volumetrics::analyse, gradation::summarize, blend::optimise,
// compaction::compute_curve, mastercurve::fit_master_curve, dem::simulate_replicates, the mix::design
// loop) and writes its tables and figures as id_*.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <thread>

#include "mix/blend.hpp"
#include "mix/compaction.hpp"
#include "mix/dem/gyratory.hpp"
#include "mix/design.hpp"
#include "mix/gradation.hpp"
#include "mix/error.hpp"
#include "mix/io/compaction_table.hpp"
#include "mix/io/gradation_table.hpp"
#include "mix/io/mastercurve_table.hpp"
#include "mix/io/roles.hpp"
#include "mix/io/volumetrics_table.hpp"
#include "mix/mastercurve.hpp"
#include "mix/report/design.hpp"
#include "mix/stats/anova.hpp"
#include "mix/stats/cld.hpp"
#include "mix/stats/correlation.hpp"
#include "mix/stats/tukey.hpp"
#include "mix/volumetrics.hpp"
#include "section.hpp"

namespace mix::report::detail {
namespace {

using io::Cell;
namespace fs = std::filesystem;

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf", "#7f7f7f"};

Cell opt_fixed(double v, int d) { return std::isfinite(v) ? Cell::fixed(v, d) : Cell::missing(); }

struct StudyInput {
  const Project& p;
  const Study& s;
  io::Table table;
  std::string file;  // as named in the project file
};

// A file a study reads, for the provenance's SHA-256 (Appendix A).
fs::path read_input(const SectionWriter& w, const std::string& key) {
  const fs::path path = w.context().project->existing_path(*w.context().study, key);
  auto* inputs = w.context().inputs;
  if (inputs && std::find(inputs->begin(), inputs->end(), path) == inputs->end()) inputs->push_back(path);
  return path;
}

// The study's `data` CSV (paths relative to the project file).
StudyInput load(const SectionWriter& w) {
  const auto& p = *w.context().project;
  const auto& s = *w.context().study;
  const fs::path path = read_input(w, "data");
  return {p, s, io::read_csv_file(path.string()), p.text(s, "data")};
}

// A column the project file names: "FILE:LINE: key 'K': no column 'X' in DATA (columns: ...)".
void require_column(const StudyInput& in, const std::string& key, const std::string& column) {
  if (!in.table.find(column))
    throw InputError(fmt::format("{}: no column '{}' in {} (columns: {})", in.p.where(in.s, key), column, in.file,
                                 fmt::join(in.table.names(), ", ")));
}

std::string choice(const StudyInput& in, const std::string& key, const std::vector<std::string>& allowed) {
  const std::string v = in.p.text(in.s, key, allowed.front());
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
    throw InputError(fmt::format("{}: '{}' is not one of {}", in.p.where(in.s, key), v, fmt::join(allowed, ", ")));
  return v;
}

double alpha_of(const StudyInput& in) {
  const double a = in.p.number(in.s, "alpha").value_or(0.05);
  if (!(a > 0 && a < 1)) throw InputError(fmt::format("{}: alpha must be between 0 and 1", in.p.where(in.s, "alpha")));
  return a;
}

// Errors of the library name the CSV cell; the study adds which key of the project file.
template <class F>
auto with_context(const StudyInput& in, const std::string& what, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    rethrow_with_message(e, fmt::format("{} ({}): {}", in.p.where(in.s.line), what, e.what()));
  }
}

std::string unit_of(const std::string& column) {
  static const std::vector<std::pair<std::string, std::string>> suffixes = {
      {"_mm", "mm"}, {"_pct", "%"}, {"_GPa", "GPa"}, {"_MPa", "MPa"}, {"_kPa", "kPa"}, {"_kN", "kN"},
      {"_C", "°C"},  {"_s", "s"},   {"_g", "g"},     {"_J", "J"},     {"_kJ_m2", "kJ/m2"}};
  for (const auto& [suf, u] : suffixes)
    if (column.size() > suf.size() && column.compare(column.size() - suf.size(), suf.size(), suf) == 0) return u;
  return "-";
}

}  // namespace

// ------------------------------------------------------------------ anova / tukey

void anova_study(SectionWriter& w) {
  const auto in = load(w);
  const auto& t = in.table;
  const auto& p = in.p;
  const auto& s = in.s;
  const bool tukey = s.kind == "tukey";
  const double alpha = alpha_of(in);
  const bool summary = s.has("mean");
  const std::string method =
      tukey ? choice(in, "method", {"tukey", "games-howell"}) : choice(in, "method", {"fisher", "welch"});
  for (const char* key : {"group", "mean", "sd", "cv", "n"})
    if (s.has(key)) require_column(in, key, p.text(s, key));
  for (const char* key : {"responses", "strata"})
    for (const auto& c : p.texts(s, key)) require_column(in, key, c);
  if (!summary)
    for (const char* key : {"sd", "cv", "n", "sd_type"})
      if (s.has(key))
        throw InputError(fmt::format("{}: only with summary rows (give 'mean' too)", p.where(s, key)));
  if (summary && (!s.has("n") || s.has("sd") == s.has("cv")))
    throw InputError(fmt::format("{}: summary rows need 'mean', 'n' and exactly one of 'sd' or 'cv'", p.where(s, "mean")));
  if (summary && s.has("responses"))
    throw InputError(fmt::format("{}: not used with summary rows (the response is 'mean')", p.where(s, "responses")));
  const std::string sd_type = summary ? choice(in, "sd_type", {"sample", "population"}) : "sample";

  io::RoleRequest req;
  if (s.has("group")) req.group = p.text(s, "group");
  req.responses = p.texts(s, "responses");
  if (s.has("strata")) req.by = p.texts(s, "strata");
  if (summary) req.reserved = {p.text(s, "mean"), p.text(s, "n"), s.has("sd") ? p.text(s, "sd") : p.text(s, "cv")};
  auto roles = with_context(in, "columns", [&] { return io::infer_roles(t, req); });
  if (summary) roles.responses = {t.column_index(p.text(s, "mean"))};
  if (roles.responses.empty())
    throw InputError(fmt::format("{}: no numeric response column in {} (columns: {})", p.where(s.line), in.file,
                                 fmt::join(t.names(), ", ")));
  const auto& gcol = t.columns[roles.group];
  std::vector<std::string> strata_names, response_names;
  for (auto c : roles.strata) strata_names.push_back(t.columns[c].name);
  for (auto c : roles.responses) response_names.push_back(t.columns[c].name);
  w.paragraph(fmt::format("{} of {} ({}): group {}; strata {}; responses {}. alpha = {:g}.",
                          tukey ? (method == "tukey" ? "Tukey HSD (Tukey-Kramer) after a one-way ANOVA"
                                                     : "Games-Howell comparisons after a one-way ANOVA")
                                : "One-way ANOVA",
                          in.file, summary ? "summary rows: mean, SD or CV and n per group" : "raw replicates",
                          gcol.name, strata_names.empty() ? "none" : fmt::format("{}", fmt::join(strata_names, ", ")),
                          fmt::format("{}", fmt::join(response_names, ", ")), alpha));

  std::vector<io::Stratum> strata;
  if (roles.strata.empty()) {
    strata.emplace_back();
    for (std::size_t r = 0; r < t.rows(); ++r) strata.back().rows.push_back(r);
  } else {
    strata = io::split_strata(t, roles.strata);
  }
  io::TextTable overview;
  overview.title = "Summary: one-way ANOVA of every response and stratum";
  overview.header = {"Response", "Stratum", "Groups", "F", "p", tukey ? "Letter groups" : "Means differ"};
  std::size_t analysis = 0;
  for (const auto& st : strata) {
    std::vector<std::string> sv;
    for (const auto& [k, v] : st.values) sv.push_back(k + " = " + v);
    const std::string stratum = sv.empty() ? "" : fmt::format("{}", fmt::join(sv, ", "));
    for (std::size_t resp : roles.responses) {
      ++analysis;
      const auto& col = t.columns[resp];
      const std::string unit = unit_of(col.name);
      const std::string label = col.name + (stratum.empty() ? "" : " (" + stratum + ")");
      w.progress(fmt::format("{}: {}", s.id, label));
      stats::AnovaTable a;
      std::vector<double> values;
      std::vector<std::uint32_t> codes;
      if (summary) {
        const auto& mc = io::numeric_column(t, p.text(s, "mean"));
        const auto& nc = io::numeric_column(t, p.text(s, "n"));
        const auto& sc = io::numeric_column(t, s.has("sd") ? p.text(s, "sd") : p.text(s, "cv"));
        std::vector<stats::GroupSummary> groups;
        std::set<std::string> seen;
        for (std::size_t r : st.rows) {
          for (const auto* c : {&gcol, &mc, &nc, &sc})
            if (c->is_missing(r)) throw InputError(fmt::format("{}: missing value", t.where(r, c->index)));
          stats::GroupSummary g;
          g.name = gcol.text(r);
          if (!seen.insert(g.name).second)
            throw InputError(fmt::format("{}: group '{}' appears twice", t.where(r, roles.group), g.name));
          const double nv = nc.value(r);
          if (!(nv >= 1 && nv <= 1e9 && nv == std::floor(nv)))
            throw InputError(fmt::format("{}: group size must be a whole number >= 1", t.where(r, nc.index)));
          g.n = static_cast<std::size_t>(nv);
          g.mean = mc.value(r);
          g.offset = mc.offset;
          g.centred = mc.deviation[r];
          const double spread = sc.value(r);
          if (!(spread >= 0) || !std::isfinite(spread))
            throw InputError(fmt::format("{}: must be a finite number >= 0", t.where(r, sc.index)));
          g.sd = s.has("sd") ? spread : spread / 100.0 * std::fabs(g.mean);
          groups.push_back(g);
        }
        a = with_context(in, label, [&] {
          return stats::one_way_anova_summary(
              groups, sd_type == "population" ? stats::SdType::population : stats::SdType::sample, alpha);
        });
      } else {
        std::vector<std::size_t> rows;
        for (std::size_t r : st.rows)
          if (!col.is_missing(r)) rows.push_back(r);
        for (std::size_t r : rows) {
          if (gcol.is_missing(r)) throw InputError(fmt::format("{}: missing group label", t.where(r, roles.group)));
          if (!std::isfinite(col.value(r)))
            throw InputError(fmt::format("{}: not a finite number", t.where(r, resp)));
        }
        auto g = io::group_codes(t, roles.group, rows);
        for (std::size_t r : rows) values.push_back(col.deviation[r]);
        codes = g.code;
        a = with_context(in, label, [&] { return stats::one_way_anova(values, codes, g.levels, alpha, col.offset); });
      }
      const std::string id = fmt::format("{}_{}", s.id, analysis);
      w.heading(label);
      io::TextTable groups;
      groups.title = fmt::format("Groups: {}", label);
      groups.header = {"Group", "n", unit == "-" ? "Mean" : "Mean, " + unit, unit == "-" ? "SD" : "SD, " + unit};
      for (const auto& g : a.groups)
        groups.rows.push_back({g.name, Cell::integer((long long)g.n), Cell::sig(g.mean, 5), Cell::sig(g.sd, 4)});
      w.table(groups, id + "_groups");
      io::TextTable tab;
      tab.title = fmt::format("One-way ANOVA: {}", label);
      tab.header = {"Source of Variation", "SS", "df", "MS", "F", "P-value", "F crit"};
      tab.rows.push_back({"Between Groups", Cell::sig(a.ss_between, 6), Cell::integer((long long)a.df_between),
                          Cell::sig(a.ms_between, 6), Cell::fixed(a.f, 3), Cell::sci(a.p, 2), Cell::fixed(a.f_crit, 3)});
      tab.rows.push_back({"Within Groups", Cell::sig(a.ss_within, 6), Cell::integer((long long)a.df_within),
                          Cell::sig(a.ms_within, 6), "", "", ""});
      tab.rows.push_back({"Total", Cell::sig(a.ss_total, 6), Cell::integer((long long)a.df_total), "", "", "", ""});
      const bool differ = a.p < alpha;
      tab.notes.push_back(differ ? fmt::format("Means differ significantly (p = {:.3g} < alpha = {:g}).", a.p, alpha)
                                 : fmt::format("No significant difference between means (p = {:.3g} >= alpha = {:g}).",
                                               a.p, alpha));
      if (!summary) {
        const auto bf = stats::brown_forsythe(values, codes, a.groups.size());
        if (std::isfinite(bf.p))
          tab.notes.push_back(fmt::format("Brown-Forsythe test of equal variances: F({:g}, {:g}) = {:.3f}, p = {:.3g}{}.",
                                          bf.df1, bf.df2, bf.f, bf.p,
                                          bf.p < alpha ? " (variances differ: consider method = \"games-howell\")" : ""));
      }
      if (method == "welch") {
        const auto wa = stats::welch_anova(a.groups);
        tab.notes.push_back(fmt::format("Welch's ANOVA: F({:g}, {:.2f}) = {:.3f}, p = {:.3g}.", wa.df1, wa.df2, wa.f, wa.p));
      }
      w.table(tab, id + "_anova");
      std::string letters_text = differ ? "yes" : "no";
      if (tukey) {
        const auto r = with_context(in, label, [&] {
          return method == "tukey" ? stats::tukey_hsd(a) : stats::games_howell(a.groups, alpha);
        });
        const auto cld = stats::compact_letter_display(r);
        const auto means = stats::common_origin_means(r.groups);
        std::vector<std::size_t> order(r.groups.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::stable_sort(order.begin(), order.end(), [&](auto x, auto y) { return means[x] > means[y]; });
        io::TextTable letters;
        letters.title = fmt::format("Letter groups: {} (groups sharing a letter do not differ at alpha = {:g})", label,
                                    alpha);
        letters.header = {"Group", "n", unit == "-" ? "Mean" : "Mean, " + unit, "Letters"};
        std::vector<std::string> parts;
        for (auto i : order) {
          letters.rows.push_back({r.groups[i].name, Cell::integer((long long)r.groups[i].n), Cell::sig(r.groups[i].mean, 5),
                                  cld.letters[i]});
          parts.push_back(r.groups[i].name + " " + cld.letters[i]);
        }
        w.table(letters, id + "_letters");
        io::TextTable pairs;
        pairs.title = fmt::format("{} pairs: {}", method == "tukey" ? "Tukey HSD" : "Games-Howell", label);
        pairs.header = {"Pair", "Difference", "Lower", "Upper", "p adj", "Significant"};
        std::size_t nsig = 0;
        for (const auto& pr : r.pairs) {
          pairs.rows.push_back({r.groups[pr.a].name + " - " + r.groups[pr.b].name, Cell::sig(pr.diff, 4),
                                Cell::sig(pr.lwr, 4), Cell::sig(pr.upr, 4), Cell::fixed(pr.p_adj, 4),
                                pr.significant ? "yes" : "no"});
          nsig += pr.significant;
        }
        w.table(pairs, id + "_pairs");
        w.figure(letters_figure(r, cld, col.name, unit), id + "_letters",
                 fmt::format("{}: means +/- SD with letter groups", label));
        w.figure(intervals_figure(r, col.name, unit), id + "_pairs",
                 fmt::format("{}: simultaneous {:g}% intervals ({} of {} pairs significant)", label, 100 * (1 - alpha),
                             nsig, r.pairs.size()));
        letters_text = fmt::format("{}", fmt::join(parts, ", "));
        w.finding(fmt::format("{}: {} of {} pairs differ at alpha = {:g}; letters {}", label, nsig, r.pairs.size(),
                              alpha, letters_text));
      } else {
        w.finding(fmt::format("{}: {} (F = {:.3f}, p = {:.3g})", label,
                              differ ? "means differ" : "no significant difference between means", a.f, a.p));
      }
      overview.rows.push_back({col.name, stratum, Cell::integer((long long)a.groups.size()), Cell::fixed(a.f, 3),
                               Cell::sci(a.p, 2), letters_text});
    }
  }
  if (analysis > 1) w.table(overview, s.id + "_summary");
}

// ------------------------------------------------------------------ pearson

void pearson_study(SectionWriter& w) {
  const auto in = load(w);
  const auto& t = in.table;
  const std::string method = choice(in, "method", {"pearson", "spearman", "kendall"});
  const double alpha = alpha_of(in);
  std::vector<std::string> names = in.p.texts(in.s, "columns");
  for (const auto& c : names) require_column(in, "columns", c);
  if (names.empty())
    for (const auto& c : t.columns)
      if (c.is_numeric() && c.missing < t.rows()) names.push_back(c.name);
  if (names.size() < 2)
    throw InputError(fmt::format("{}: a correlation needs two numeric columns ({} has {})", in.p.where(in.s.line),
                                 in.file, names.size()));
  std::vector<std::vector<double>> cols;
  for (const auto& n : names) {
    const auto& c = with_context(in, "columns", [&]() -> const io::Column& { return io::numeric_column(t, n); });
    std::vector<double> v;
    for (std::size_t r = 0; r < t.rows(); ++r) v.push_back(c.is_missing(r) ? NAN : c.value(r));
    cols.push_back(v);
  }
  const auto m = with_context(in, "correlation", [&] {
    return stats::correlation_matrix(cols, names,
                                     method == "pearson"    ? stats::CorrelationMethod::pearson
                                     : method == "spearman" ? stats::CorrelationMethod::spearman
                                                            : stats::CorrelationMethod::kendall);
  });
  w.paragraph(fmt::format("{} correlation of {} columns of {} (pairwise-complete rows); alpha = {:g}.",
                          method == "pearson" ? "Pearson" : method == "spearman" ? "Spearman" : "Kendall",
                          names.size(), in.file, alpha));
  io::TextTable mat;
  mat.title = fmt::format("Correlation coefficients ({}; lower triangle)", method);
  mat.header = {"Variable"};
  for (const auto& n : names) mat.header.push_back(n);
  io::TextTable pairs;
  pairs.title = "Every pair: coefficient, p-value, n";
  pairs.header = {"Row", "Column", "r", "p", "n", "Significant"};
  const std::size_t k = names.size();
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<Cell> row{names[i]};
    for (std::size_t j = 0; j < k; ++j) {
      row.push_back(j <= i ? Cell::fixed(m.r(i, j), 3) : Cell(""));
      if (j < i) {
        const bool sig = m.p(i, j) < alpha;
        pairs.rows.push_back({names[i], names[j], Cell::fixed(m.r(i, j), 3), Cell::sci(m.p(i, j), 2),
                              Cell::integer(m.n(i, j)), sig ? "yes" : "no"});
        if (sig)
          w.finding(fmt::format("{} and {}: r = {:.3f} (p = {:.3g}, n = {})", names[i], names[j], m.r(i, j), m.p(i, j),
                                m.n(i, j)));
      }
    }
    mat.rows.push_back(row);
  }
  if (std::none_of(pairs.rows.begin(), pairs.rows.end(), [](const auto& r) { return r.back().text == "yes"; }))
    w.finding(fmt::format("no pair of the {} columns is significantly correlated at alpha = {:g}", k, alpha));
  w.table(mat, in.s.id + "_matrix");
  w.table(pairs, in.s.id + "_pairs");
}

// ------------------------------------------------------------------ volumetrics

void volumetrics_study(SectionWriter& w) {
  const auto in = load(w);
  const auto& t = in.table;
  const auto& p = in.p;
  const auto& s = in.s;
  const auto nmas = p.number(s, "nmas_mm");
  const auto traffic = p.number(s, "traffic_million_esals");
  if (nmas) with_context(in, "nmas_mm", [&] { return volumetrics::vma_minimum(*nmas); });
  std::optional<std::size_t> name_col;
  if (s.has("specimen_column")) {
    require_column(in, "specimen_column", p.text(s, "specimen_column"));
    name_col = t.column_index(p.text(s, "specimen_column"));
  } else {
    for (const char* c : {"specimen", "specimen_id", "sample", "mix", "id"})
      if ((name_col = t.find(c))) break;
  }
  const auto columns = io::specimen_columns(t);
  for (const char* f : {"gmm", "gmb"})
    if (!columns.count(f))
      throw InputError(fmt::format("{}: {} has no '{}' column (columns: {})", p.where(s, "data"), in.file, f,
                                   fmt::join(t.names(), ", ")));
  w.paragraph(fmt::format("Volumetric properties (AASHTO R 35 / MS-2) of the {} specimens of {}{}.", t.rows(), in.file,
                          nmas ? fmt::format(", checked against AASHTO M 323 for {:g} mm NMAS{}", *nmas,
                                             traffic ? fmt::format(" and {:g} million ESALs", *traffic) : "")
                               : ""));
  io::TextTable tab;
  tab.title = "Volumetric properties";
  tab.header = {"Specimen", "Gmm", "Gmb", "Air voids, %", "VMA, %", "VFA, %", "Pbe, %", "Dust proportion", "Criteria"};
  std::size_t passing = 0, checked = 0;
  std::vector<std::string> failing;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    auto sin = io::specimen_input(t, columns, r);
    sin.name = name_col ? t.columns[*name_col].text(r) : fmt::format("row {}", r + 1);
    const auto v = with_context(in, fmt::format("line {} of {}", t.line[r], in.file), [&] { return volumetrics::analyse(sin); });
    auto q = [](const volumetrics::Quantity& x, int d) { return x.known() ? Cell::fixed(x.value, d) : Cell::missing(); };
    std::string verdict = "-";
    if (nmas) {
      const auto crit = volumetrics::check_criteria(v, nmas, traffic);
      std::vector<std::string> fails;
      for (const auto& c : crit)
        if (!c.pass)
          fails.push_back(fmt::format("{} {:.2f} outside {}-{}", c.name, c.value, c.min ? fmt::format("{:g}", *c.min) : "",
                                      c.max ? fmt::format("{:g}", *c.max) : ""));
      if (!crit.empty()) {
        ++checked;
        verdict = fails.empty() ? "pass" : fmt::format("fail: {}", fmt::join(fails, "; "));
        if (fails.empty()) ++passing;
        else failing.push_back(sin.name);
      }
    }
    tab.rows.push_back({sin.name, q(v.gmm, 3), q(v.gmb, 3), q(v.va_pct, 2), q(v.vma_pct, 2), q(v.vfa_pct, 1),
                        q(v.pbe_pct, 2), q(v.dust_proportion, 2), verdict});
  }
  w.table(tab, s.id + "_volumetrics");
  if (checked)
    w.finding(fmt::format("{} of {} specimens pass the M 323 criteria{}", passing, checked,
                          failing.empty() ? "" : fmt::format(" (failing: {})", fmt::join(failing, ", "))));
  else
    w.finding(fmt::format("{} specimens analysed (no criteria: give nmas_mm)", t.rows()));
}

// ------------------------------------------------------------------ compaction

namespace {

std::optional<std::size_t> find_any(const io::Table& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (auto i = t.find(n)) return i;
  return std::nullopt;
}

// Specimens from a tidy table: specimen, gyration (N), height_mm or percent_gmm, and
// per specimen gmm, mass_g, gmb_final, diameter_mm (the columns `mixtool compaction` reads).
std::vector<compaction::Specimen> read_specimens(const StudyInput& in, bool use_percent) {
  const auto& t = in.table;
  auto n_col = find_any(t, {"N", "gyration", "gyrations", "gyration_number"});
  auto h_col = find_any(t, {"height_mm", "height"});
  auto p_col = find_any(t, {"percent_gmm", "pct_gmm"});
  if (!n_col || (!h_col && !p_col) || (use_percent && !p_col))
    throw InputError(fmt::format("{}: {} needs a 'gyration' column and a '{}' column (columns: {})",
                                 in.p.where(in.s, "data"), in.file, use_percent || !h_col ? "percent_gmm" : "height_mm",
                                 fmt::join(t.names(), ", ")));
  const std::size_t vcol = use_percent || !h_col ? *p_col : *h_col;
  const bool heights = vcol == (h_col ? *h_col : std::size_t(-1));
  auto s_col = find_any(t, {"specimen", "specimen_id", "sample"});
  auto per = [&](std::initializer_list<const char*> names) { return find_any(t, names); };
  const auto mass = per({"mass_g"}), diam = per({"diameter_mm"}), gmb = per({"gmb_final", "gmb"}), gmm = per({"gmm"});
  std::vector<compaction::Specimen> out;
  std::map<std::string, std::size_t> index;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string id = s_col ? t.columns[*s_col].text(r) : fs::path(in.file).stem().string();
    auto [it, added] = index.emplace(id, out.size());
    if (added) {
      out.emplace_back();
      out.back().id = id;
      out.back().origin.file = t.source;
    }
    auto& sp = out[it->second];
    for (auto c : {*n_col, vcol})
      if (t.columns[c].is_missing(r) || !t.columns[c].is_numeric())
        throw InputError(fmt::format("{}: missing or not a number", t.where(r, c)));
    sp.gyrations.push_back(t.columns[*n_col].value(r));
    (heights ? sp.height_mm : sp.percent_gmm).push_back(t.columns[vcol].value(r));
    sp.origin.gyrations.push_back(t.where(r, *n_col));
    sp.origin.values.push_back(t.where(r, vcol));
    auto take = [&](std::optional<std::size_t> col, auto setter) {
      if (col && t.columns[*col].is_numeric() && !t.columns[*col].is_missing(r)) setter(t.columns[*col].value(r), t.where(r, *col));
    };
    take(mass, [&](double v, std::string w) { sp.mass_g = v; sp.origin.mass_g = w; });
    take(diam, [&](double v, std::string w) { sp.diameter_mm = v; sp.origin.diameter_mm = w; });
    take(gmb, [&](double v, std::string w) { sp.gmb_final = v; sp.origin.gmb_final = w; });
    take(gmm, [&](double v, std::string w) { sp.gmm = v; sp.origin.gmm = w; });
  }
  return out;
}

}  // namespace

void compaction_study(SectionWriter& w) {
  const auto in = load(w);
  const auto& p = in.p;
  const auto& s = in.s;
  compaction::CriteriaOptions copt;
  copt.table = with_context(in, "criteria", [&] { return compaction::parse_criteria(p.text(s, "criteria", "aashto")); });
  copt.traffic_esals_million = p.number(s, "traffic_million_esals");
  if (auto v = p.number(s, "ndesign")) copt.ndesign = static_cast<int>(*v);
  if (auto v = p.number(s, "ninitial")) copt.ninitial = static_cast<int>(*v);
  if (auto v = p.number(s, "nmax")) copt.nmax = static_cast<int>(*v);
  with_context(in, "gyration levels", [&] { return compaction::criteria_levels(copt); });
  compaction::LockingOptions lopt;
  lopt.rule = with_context(in, "locking_rule", [&] { return compaction::parse_locking_rule(p.text(s, "locking_rule", "pine")); });
  std::vector<compaction::ModelKind> models;
  for (const auto& m : p.texts(s, "models")) models.push_back(with_context(in, "models", [&] { return compaction::parse_model(m); }));
  if (models.empty()) models = compaction::all_models();
  const auto specimens = read_specimens(in, p.boolean(s, "use_percent_gmm").value_or(false));
  w.paragraph(fmt::format("Gyratory compaction of the {} specimens of {}: %Gmm(N) from the recorded heights (AASHTO "
                          "T 312 / R 35, corrected with the measured final Gmb where given), the {} criteria, the "
                          "locking point ({} rule), densification indices and {} curve model(s) compared by AIC.",
                          specimens.size(), in.file, compaction::criteria_name(copt.table),
                          compaction::locking_rule_name(lopt.rule), models.size()));
  io::TextTable crit;
  crit.title = "Densification criteria";
  crit.header = {"Specimen", "Check", "N", "%Gmm", "Requirement", "Pass"};
  io::TextTable lock;
  lock.title = "Locking point and densification indices";
  lock.header = {"Specimen", "Basis", "Locking point N", "%Gmm at locking point", "CDI", "TDI", "Best model (AIC)",
                 "RMSE, %Gmm"};
  io::Figure fig;
  fig.title = "Gyratory compaction curves";
  fig.xlabel = "Gyrations, N";
  fig.ylabel = "%Gmm";
  fig.logx = true;
  fig.key = "bottom right";
  std::size_t pass_all = 0;
  for (std::size_t i = 0; i < specimens.size(); ++i) {
    const auto& sp = specimens[i];
    w.progress(fmt::format("{}: {}", s.id, sp.id));
    const auto curve = with_context(in, "specimen " + sp.id, [&] { return compaction::compute_curve(sp); });
    const auto k = compaction::check_criteria(curve, copt);
    std::vector<std::string> failed;  // the table's checks (the Superpave 5 target is shown, not judged)
    for (const auto& c : k.checks) {
      crit.rows.push_back({sp.id, c.name, Cell::integer((long long)c.n), opt_fixed(c.value, 2), c.requirement,
                           c.pass ? (*c.pass ? "yes" : "no") : Cell::missing()});
      if (c.name.rfind("Superpave 5", 0) != 0 && c.pass && !*c.pass)
        failed.push_back(fmt::format("{} {:.2f}, required {}", c.name, c.value, c.requirement));
    }
    const bool ok = failed.empty();
    pass_all += ok;
    const auto lp = compaction::locking_point(curve, lopt);
    const auto fits = compaction::fit_models(curve, models);
    const compaction::ModelFit* best = nullptr;
    for (const auto& f : fits)
      if (f.ok && (!best || f.result.aic < best->result.aic)) best = &f;
    const auto idx = compaction::densification_indices(curve, k.ninitial > 0 ? k.ninitial : 8, best);
    lock.rows.push_back({sp.id, curve.basis, lp.found ? Cell::integer((long long)lp.n) : Cell::missing(),
                         opt_fixed(lp.percent_gmm, 2), opt_fixed(idx.cdi, 1), opt_fixed(idx.tdi, 1),
                         best ? compaction::model_name(best->kind) : Cell::missing(),
                         best ? opt_fixed(best->result.rmse, 3) : Cell::missing()});
    io::Series m;
    m.title = sp.id;
    m.style = "points";
    m.color = kColors[i % 8];
    m.x = curve.N;
    m.y = curve.percent_gmm;
    fig.series.push_back(m);
    if (best) {
      io::Series line;
      line.style = "lines";
      line.color = kColors[i % 8];
      const double n0 = curve.N.front(), n1 = curve.N.back();
      for (int j = 0; j <= 80; ++j) {
        const double n = n0 * std::pow(n1 / n0, j / 80.0);
        line.x.push_back(n);
        line.y.push_back(best->predict(n));
      }
      fig.series.push_back(line);
    }
    const double at_ndes = compaction::percent_gmm_at(curve, k.ndesign);
    w.finding(fmt::format("{}: {:.2f} %Gmm at Ndesign = {}; {} {} criteria{}{}", sp.id, at_ndes, k.ndesign,
                          ok ? "meets the" : "fails the", k.table,
                          ok ? "" : fmt::format(" ({})", fmt::join(failed, "; ")),
                          lp.found ? fmt::format("; locking point N = {:g}", lp.n) : ""));
  }
  w.table(crit, s.id + "_criteria");
  w.table(lock, s.id + "_indices");
  w.figure(fig, s.id + "_curves", "Measured %Gmm (points) and the best-fitting model of each specimen (lines)");
  if (specimens.size() > 1) w.finding(fmt::format("{} of {} specimens meet every criterion", pass_all, specimens.size()));
}

// ------------------------------------------------------------------ master curve

void mastercurve_study(SectionWriter& w) {
  const auto in = load(w);
  const auto& p = in.p;
  const auto& s = in.s;
  const auto data = with_context(in, "data", [&] { return io::mastercurve_points_from_table(in.table); });
  mastercurve::Options o;
  o.unit = data.unit;
  o.model = with_context(in, "model", [&] {
    return mastercurve::parse_model(p.text(s, "model", data.creep ? "power" : "sigmoid"));
  });
  o.shift = with_context(in, "shift", [&] { return mastercurve::parse_shift(p.text(s, "shift", "polynomial")); });
  o.tref_C = p.number(s, "tref_C").value_or(data.creep ? -12.0 : 21.1);
  w.paragraph(fmt::format("{} master curves of {}: {} model, {} shift, Tref = {:g} °C; fitted in log10 space.",
                          data.creep ? "Creep stiffness" : "Dynamic modulus", in.file,
                          mastercurve::model_name(o.model), mastercurve::shift_name(o.shift), o.tref_C));
  io::TextTable params;
  params.title = "Fitted parameters";
  params.header = {"Mix", "Parameter", "Unit", "Estimate", "Std. error"};
  io::TextTable fitq;
  fitq.title = "Goodness of fit (log10 modulus)";
  fitq.header = {"Mix", "Points", "Se/Sy", "R squared"};
  io::TextTable shifts;
  shifts.title = "Shift factors";
  shifts.header = {"Mix", "Temperature, °C", "log10 aT", "Std. error", "Points"};
  io::Figure fig;
  fig.title = data.creep ? "Creep stiffness master curves" : "Dynamic modulus master curves";
  fig.xlabel = data.creep ? "Reduced time, s" : "Reduced frequency, Hz";
  fig.ylabel = (data.creep ? "S(t), " : "|E*|, ") + data.unit;
  fig.logx = fig.logy = true;
  fig.key = data.creep ? "top right" : "bottom right";
  std::size_t i = 0;
  for (const auto& set : data.sets) {
    w.progress(fmt::format("{}: {}", s.id, set.mix));
    const auto fit = with_context(in, "mix " + set.mix, [&] { return mastercurve::fit_master_curve(set.points, o, set.mix); });
    for (const auto& par : fit.parameters)
      params.rows.push_back({set.mix, par.name, par.unit, Cell::sig(par.value, 5), Cell::sig(par.std_error, 3)});
    fitq.rows.push_back({set.mix, Cell::integer((long long)fit.n), Cell::fixed(fit.se_sy, 3), Cell::fixed(fit.r_squared, 4)});
    for (const auto& sf : fit.shift_factors)
      shifts.rows.push_back({set.mix, Cell::sig(sf.temperature_C, 4), Cell::fixed(sf.log10_aT, 3),
                             Cell::fixed(sf.std_error, 3), Cell::integer((long long)sf.points)});
    io::Series pts, line;
    pts.title = set.mix;
    pts.style = "points";
    line.style = "lines";
    pts.color = line.color = kColors[i++ % 8];
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& pf : fit.points) {
      pts.x.push_back(pf.reduced_x);
      pts.y.push_back(pf.measured);
      lo = std::min(lo, std::log10(pf.reduced_x));
      hi = std::max(hi, std::log10(pf.reduced_x));
    }
    for (int j = 0; j <= 100; ++j) {
      const double lx = lo + (hi - lo) * j / 100.0;
      line.x.push_back(std::pow(10.0, lx));
      line.y.push_back(std::pow(10.0, mastercurve::log10_master(fit.curve, lx)));
    }
    fig.series.push_back(pts);
    fig.series.push_back(line);
    w.finding(fmt::format("{}: {} master curve fits {} points with Se/Sy = {:.3f} ({})", set.mix,
                          mastercurve::model_name(o.model), fit.n, fit.se_sy,
                          fit.se_sy <= 0.35 ? "excellent to good (Pellinen & Witczak 2002: <= 0.35)" : "fair to poor"));
  }
  w.table(params, s.id + "_parameters");
  w.table(fitq, s.id + "_fit");
  w.table(shifts, s.id + "_shift_factors");
  w.figure(fig, s.id + "_curves", "Measured modulus at reduced frequency or time (points) and the fitted master curves");
}

// ------------------------------------------------------------------ gradation / blend

namespace {

namespace gr = gradation;

// "NAME:LOW:HIGH" per stockpile (LOW or HIGH may be empty), as `mixtool blend --bounds`.
std::vector<blend::Bounds> study_bounds(const StudyInput& in, const std::vector<gr::Gradation>& piles) {
  std::vector<blend::Bounds> bounds;
  const auto items = in.p.texts(in.s, "bounds");
  if (items.empty()) return bounds;
  bounds.assign(piles.size(), blend::Bounds{});
  const std::string at = in.p.where(in.s, "bounds");
  for (const auto& item : items) {
    const auto c2 = item.rfind(':');
    const auto c1 = c2 == std::string::npos || c2 == 0 ? std::string::npos : item.rfind(':', c2 - 1);
    if (c1 == std::string::npos)
      throw InputError(fmt::format("{}: '{}' is not \"STOCKPILE:LOW:HIGH\" (e.g. \"rock_fines:20:50\")", at, item));
    const std::string name = item.substr(0, c1), lo = item.substr(c1 + 1, c2 - c1 - 1), hi = item.substr(c2 + 1);
    auto it = std::find_if(piles.begin(), piles.end(), [&](const gr::Gradation& g) { return g.name == name; });
    if (it == piles.end()) {
      std::vector<std::string> names;
      for (const auto& g : piles) names.push_back(g.name);
      throw InputError(fmt::format("{}: no stockpile '{}' (stockpiles: {})", at, name, fmt::join(names, ", ")));
    }
    auto num = [&](const std::string& v, double fallback) {
      if (v.empty()) return fallback;
      std::size_t used = 0;
      double x = NAN;
      try {
        x = std::stod(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || !std::isfinite(x)) throw InputError(fmt::format("{}: '{}' is not a number", at, v));
      return x;
    };
    auto& b = bounds[static_cast<std::size_t>(it - piles.begin())];
    b.lower_pct = num(lo, 0.0);
    b.upper_pct = num(hi, 100.0);
    if (b.lower_pct < 0 || b.upper_pct > 100 || b.lower_pct > b.upper_pct)
      throw InputError(fmt::format("{}: {:g}-{:g} % for '{}' is not a range within 0-100 %", at, b.lower_pct,
                                   b.upper_pct, name));
  }
  return bounds;
}

Cell opt_cell(const std::optional<double>& v, int d) { return v ? opt_fixed(*v, d) : Cell::missing(); }

std::string control_text(const std::vector<gr::ControlCheck>& control, double nmas) {
  if (control.empty()) return "-";
  std::vector<std::string> failed;
  for (const auto& c : control)
    if (c.passing && !c.pass) failed.push_back(fmt::format("{:g}", c.point.size_mm));
  return failed.empty() ? fmt::format("pass ({:g} mm NMAS)", nmas)
                        : fmt::format("fail at {} mm ({:g} mm NMAS)", fmt::join(failed, ", "), nmas);
}

// % passing per sieve, one column per gradation (the union of their sieves, largest first).
io::TextTable passing_table(const std::vector<gr::Gradation>& gs, const std::string& title) {
  std::vector<double> sieves;
  for (const auto& g : gs)
    for (double d : g.size_mm)
      if (std::none_of(sieves.begin(), sieves.end(), [&](double x) { return gr::same_sieve(x, d); })) sieves.push_back(d);
  std::sort(sieves.begin(), sieves.end(), std::greater<>());
  io::TextTable t;
  t.title = title;
  t.header = {"Sieve", "Size, mm"};
  for (const auto& g : gs) t.header.push_back(g.name + ", %");
  for (double d : sieves) {
    std::vector<Cell> row{Cell(gr::sieve_label(d)), sieve_size_cell(d)};
    for (const auto& g : gs) row.push_back(opt_cell(gr::passing_at(g, d), 1));
    t.rows.push_back(std::move(row));
  }
  return t;
}

io::Figure chart_045(const std::vector<gr::Gradation>& gs, const std::string& title) {
  io::Figure fig;
  fig.title = title;
  fig.xlabel = "Sieve size, mm (scaled to the 0.45 power)";
  fig.ylabel = "Passing, %";
  fig.key = "bottom right";
  std::size_t i = 0;
  for (const auto& g : gs) {
    io::Series s;
    s.title = g.name;
    s.style = "linespoints";
    s.color = kColors[i++ % 8];
    for (std::size_t k = 0; k < g.size_mm.size(); ++k) {
      s.x.push_back(std::pow(g.size_mm[k], 0.45));  // 0.45-power chart (FHWA)
      s.y.push_back(g.percent_passing[k]);
    }
    fig.series.push_back(std::move(s));
  }
  std::vector<double> sizes;
  for (const auto& g : gs)
    for (double d : g.size_mm)
      if (std::none_of(sizes.begin(), sizes.end(), [&](double e) { return gr::same_sieve(d, e); })) sizes.push_back(d);
  sieve_xtics_045(fig, sizes);
  return fig;
}

}  // namespace

void gradation_study(SectionWriter& w) {
  const auto in = load(w);
  const auto& p = in.p;
  const auto& s = in.s;
  if (s.has("group")) require_column(in, "group", p.text(s, "group"));
  const auto set = with_context(in, "data", [&] { return io::gradations_from_table(in.table, p.text(s, "group")); });
  gr::SummaryOptions so;
  so.nmas_mm = p.number(s, "nmas_mm");
  so.nmps_mm = p.number(s, "nmps_mm");
  so.pbe_pct = p.number(s, "pbe_pct");
  so.pb_pct = p.number(s, "pb_pct");
  so.gb = p.number(s, "gb");
  const auto all = with_context(in, "nmas_mm, nmps_mm, pbe_pct, pb_pct, gb", [&] { return gr::summarize(set.gradations, so); });
  const bool optimise = p.boolean(s, "optimise").value_or(false);
  const auto proportions = p.numbers(s, "proportions");
  const bool blending = optimise || !proportions.empty();
  if (s.has("bounds") && !optimise)
    throw InputError(fmt::format("{}: only with optimise = true", p.where(s, "bounds")));
  if (optimise && !so.nmas_mm)
    throw InputError(fmt::format("{}: optimise = true needs nmas_mm (the M 323 control points are the target)",
                                 p.where(s, "optimise")));
  w.paragraph(fmt::format("Gradation analysis of the {} gradation(s) of {}: NMAS (Superpave), AASHTO M 323 control "
                          "points, Bailey ratios, fineness modulus and surface area{}.",
                          all.size(), in.file,
                          blending ? fmt::format("; the combined gradation of the stockpiles{}",
                                                 optimise ? ", optimised to the control points" : "")
                                   : ""));
  std::vector<std::string> names;
  for (const auto& g : set.gradations) names.push_back(g.name);
  w.table(passing_table(set.gradations, fmt::format("Gradation, % passing ({})", in.file)), s.id + "_passing");
  io::TextTable prop;
  prop.title = "Gradation properties";
  prop.header = {"Gradation", "NMAS, mm", "Maximum size, mm", "NMPS, mm", "Control points (M 323)", "CA ratio",
                 "FAc ratio", "FAf ratio", "Fineness modulus", "Surface area, m2/kg", "P0.075, %"};
  if (so.pbe_pct) prop.header.push_back("Film thickness, um");
  for (const auto& a : all) {
    auto sz = [](const std::optional<double>& v) { return v ? sieve_size_cell(*v) : Cell::missing(); };
    std::vector<Cell> row{a.gradation.name, sz(a.nmas_mm), sz(a.maximum_size_mm), sz(a.nmps_mm),
                          control_text(a.control, a.control_nmas_mm),
                          a.bailey ? Cell::fixed(a.bailey->ca_ratio, 2) : Cell::missing(),
                          a.bailey ? Cell::fixed(a.bailey->fac_ratio, 2) : Cell::missing(),
                          a.bailey ? Cell::fixed(a.bailey->faf_ratio, 2) : Cell::missing(),
                          opt_cell(a.fineness_modulus, 2), opt_cell(a.surface_area_m2_per_kg, 2),
                          opt_cell(gr::passing_at(a.gradation, 0.075), 1)};
    if (so.pbe_pct) row.push_back(opt_cell(a.film_thickness_um, 1));
    prop.rows.push_back(std::move(row));
    for (const auto& n : a.notes) prop.notes.push_back(n);
    if (!blending)
      w.finding(fmt::format("{}: NMAS {}; control points {}", a.gradation.name,
                            a.nmas_mm ? fmt::format("{:g} mm", *a.nmas_mm) : "not found",
                            control_text(a.control, a.control_nmas_mm)));
  }
  w.table(prop, s.id + "_properties");
  std::vector<gr::Gradation> charted = set.gradations;
  if (blending) {
    const auto& piles = set.gradations;
    std::vector<blend::Target> targets;
    if (so.nmas_mm) targets = with_context(in, "nmas_mm", [&] { return blend::band_targets(*so.nmas_mm); });
    struct Blend {
      std::string name;
      blend::Result r;
    };
    std::vector<Blend> blends;
    if (optimise) {
      const auto bounds = study_bounds(in, piles);
      blends.push_back({"optimised", with_context(in, "optimise", [&] { return blend::optimise(piles, targets, bounds); })});
    }
    if (!proportions.empty()) {
      if (proportions.size() != piles.size())
        throw InputError(fmt::format("{}: {} values for {} stockpiles ({})", p.where(s, "proportions"),
                                     proportions.size(), piles.size(), fmt::join(names, ", ")));
      try {
        blends.push_back({"given", blend::evaluate(piles, targets, proportions)});
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", p.where(s, "proportions"), e.what()));
      }
    }
    io::TextTable bt;
    bt.title = "Blend proportions, % of aggregate";
    bt.header = {"Stockpile"};
    for (const auto& b : blends) bt.header.push_back(b.name + ", %");
    for (std::size_t k = 0; k < piles.size(); ++k) {
      std::vector<Cell> row{piles[k].name};
      for (const auto& b : blends) row.push_back(Cell::fixed(b.r.proportions_pct[k], 1));
      bt.rows.push_back(std::move(row));
    }
    std::vector<gr::Gradation> combined;
    io::TextTable ct;
    ct.title = "Combined gradation against the control points";
    ct.header = {"Blend", "NMAS, mm", "Control points (M 323)", "Band deviation, sum of squares, %²"};
    for (auto& b : blends) {
      b.r.combined.name = b.name + " blend";
      combined.push_back(b.r.combined);
      const double nmas = so.nmas_mm ? *so.nmas_mm : gr::nominal_maximum_size(b.r.combined);
      const auto control = gr::check_control_points(b.r.combined, nmas);
      ct.rows.push_back({b.r.combined.name, sieve_size_cell(nmas), control_text(control, nmas),
                         targets.empty() ? Cell::missing() : Cell::sig(b.r.weighted_sse, 4)});
      std::vector<std::string> parts;
      for (std::size_t k = 0; k < piles.size(); ++k)
        parts.push_back(fmt::format("{} {:.1f} %", piles[k].name, b.r.proportions_pct[k]));
      w.finding(fmt::format("{} blend ({}): control points {}", b.name, fmt::join(parts, ", "),
                            control_text(control, nmas)));
    }
    w.table(bt, s.id + "_proportions");
    w.table(passing_table(combined, "Combined gradation, % passing"), s.id + "_combined");
    w.table(ct, s.id + "_blend_check");
    for (const auto& g : combined) charted.push_back(g);
  }
  w.figure(chart_045(charted, "Gradations (0.45-power chart)"), s.id + "_chart",
           "Percent passing against sieve size to the 0.45 power");
}

// ------------------------------------------------------------------ dem

void dem_study(SectionWriter& w) {
  const auto in = load(w);
  const auto& p = in.p;
  const auto& s = in.s;
  const bool has_blend = in.table.find("blend").has_value();
  const auto set = with_context(in, "data", [&] { return io::gradations_from_table(in.table, has_blend ? "blend" : ""); });
  std::vector<std::string> names;
  for (const auto& g : set.gradations) names.push_back(g.name);
  std::vector<std::string> chosen = p.texts(s, "blends");
  for (const auto& c : chosen)
    if (std::find(names.begin(), names.end(), c) == names.end())
      throw InputError(fmt::format("{}: no gradation '{}' in {} (have {})", p.where(s, "blends"), c, in.file,
                                   fmt::join(names, ", ")));
  if (chosen.empty()) chosen = names;
  dem::GyratorySettings gs;
  if (auto v = p.number(s, "gyrations")) gs.gyrations = static_cast<int>(*v);
  if (auto v = p.number(s, "particles")) {
    if (!(*v >= 20 && *v <= 400000))
      throw InputError(fmt::format("{}: particles must be 20 to 400000", p.where(s, "particles")));
    gs.particles = static_cast<std::size_t>(*v);
  }
  if (auto v = p.number(s, "seed")) gs.seed = static_cast<std::uint64_t>(*v);
  const int replicates = static_cast<int>(p.number(s, "replicates").value_or(3));
  if (replicates < 1 || replicates > 100)
    throw InputError(fmt::format("{}: replicates must be 1 to 100", p.where(s, "replicates")));
  // A measured curve: gyration, percent_gmm (specimens averaged per gyration).
  std::map<int, double> measured;  // N -> mean %Gmm
  std::string measured_file;
  if (s.has("measured")) {
    measured_file = p.text(s, "measured");
    const auto mt = io::read_csv_file(read_input(w, "measured").string());
    const auto curve = with_context(in, "measured", [&] { return io::measured_curve(mt); });
    for (std::size_t k = 0; k < curve.gyration.size(); ++k) measured[curve.gyration[k]] = curve.percent_gmm[k];
  }
  w.paragraph(fmt::format("DEM prediction (Chapters 3-4) of the gyratory compaction curve of {} candidate gradation(s) "
                          "of {}: {} replicate(s) {}, {} gyrations, seeds {}..{}{}.",
                          chosen.size(), in.file, replicates,
                          s.has("particles") ? fmt::format("of {} particles each", gs.particles)
                                             : fmt::format("each in a {:g} d_max mould (the calibration's)",
                                                           gs.mould_diameter_dmax),
                          gs.gyrations, gs.seed,
                          gs.seed + static_cast<std::uint64_t>(replicates) - 1,
                          measured_file.empty() ? "" : fmt::format("; measured curve {}", measured_file)));
  io::TextTable sum;
  sum.title = "Predicted %Gmm";
  sum.header = {"Gradation", "Initial %Gmm (N = 0)", "%Gmm at N = 1", fmt::format("%Gmm at N = {}", gs.gyrations), "SD at N = " + std::to_string(gs.gyrations)};
  if (!measured.empty()) sum.header.push_back("RMSE against measured, %Gmm");
  io::TextTable curves;
  curves.title = "Predicted compaction curves, %Gmm (mean and SD of the replicates)";
  curves.header = {"N"};
  io::Figure fig;
  fig.title = "Predicted gyratory compaction curves";
  fig.xlabel = "Gyrations, N";
  fig.ylabel = "%Gmm";
  fig.logx = true;
  fig.key = "bottom right";
  std::vector<dem::ReplicateSummary> results;
  std::size_t i = 0;
  for (const auto& name : chosen) {
    const auto& g = set.gradations[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin())];
    dem::MixDesign mix;
    mix.gradation = g;
    mix.pb_pct = *p.number(s, "pb_pct");
    mix.gsb = *p.number(s, "gsb");
    mix.gb = *p.number(s, "gb");
    mix.gmm = *p.number(s, "gmm");
    if (auto v = p.number(s, "coarse_cut_mm")) mix.coarse_cut_mm = *v;
    w.progress(fmt::format("{}: {}", s.id, name));
    const auto rs = with_context(in, "gradation " + name, [&] {
      dem::mix_volumes(mix);
      dem::validate_settings(mix, gs);
      return dem::simulate_replicates(mix, gs, replicates);
    });
    double init = 0;
    for (const auto& run : rs.runs) init += run.initial_percent_gmm / static_cast<double>(rs.runs.size());
    std::vector<Cell> row{name, Cell::fixed(init, 2), Cell::fixed(rs.mean.front(), 2), Cell::fixed(rs.mean.back(), 2),
                          replicates > 1 ? Cell::fixed(rs.stdev.back(), 2) : Cell::missing()};
    double rmse = NAN;
    if (!measured.empty()) {
      double ss = 0;
      int k = 0;
      for (std::size_t j = 0; j < rs.gyration.size(); ++j)
        if (auto it = measured.find(rs.gyration[j]); it != measured.end()) {
          const double d = rs.mean[j] - it->second;
          ss += d * d;
          ++k;
        }
      if (k) rmse = std::sqrt(ss / k);
      row.push_back(opt_fixed(rmse, 2));
    }
    sum.rows.push_back(std::move(row));
    curves.header.push_back(name + " mean");
    curves.header.push_back(name + " SD");
    io::Series line, lo, hi;
    line.title = name;
    line.style = "lines";
    lo.style = hi.style = "lines";
    line.color = lo.color = hi.color = kColors[i++ % 8];
    for (std::size_t j = 0; j < rs.gyration.size(); ++j) {
      line.x.push_back(rs.gyration[j]);
      line.y.push_back(rs.mean[j]);
      lo.x.push_back(rs.gyration[j]);
      lo.y.push_back(rs.mean[j] - rs.stdev[j]);
      hi.x.push_back(rs.gyration[j]);
      hi.y.push_back(rs.mean[j] + rs.stdev[j]);
    }
    fig.series.push_back(line);
    if (replicates > 1) {
      fig.series.push_back(lo);
      fig.series.push_back(hi);
    }
    w.finding(fmt::format("{}: predicted {:.2f} %Gmm at N = {}{}", name, rs.mean.back(), gs.gyrations,
                          std::isfinite(rmse) ? fmt::format(" (RMSE {:.2f} %Gmm against {})", rmse, measured_file) : ""));
    results.push_back(rs);
  }
  if (!measured.empty()) {
    curves.header.push_back("Measured");
    io::Series m;
    m.title = "measured";
    m.style = "points";
    m.color = "#000000";
    for (const auto& [n, pct] : measured) {
      m.x.push_back(n);
      m.y.push_back(pct);
    }
    fig.series.push_back(m);
  }
  for (std::size_t j = 0; j < results.front().gyration.size(); ++j) {
    const int n = results.front().gyration[j];
    std::vector<Cell> row{Cell::integer(n)};
    for (const auto& rs : results) {
      row.push_back(Cell::fixed(rs.mean[j], 2));
      row.push_back(replicates > 1 ? Cell::fixed(rs.stdev[j], 2) : Cell::missing());
    }
    if (!measured.empty()) {
      auto it = measured.find(n);
      row.push_back(it == measured.end() ? Cell::missing() : Cell::fixed(it->second, 2));
    }
    curves.rows.push_back(std::move(row));
  }
  w.table(sum, s.id + "_summary");
  w.table(curves, s.id + "_curves");
  w.figure(fig, s.id + "_curves", replicates > 1 ? "Predicted mean %Gmm (line) with mean +/- SD (thin lines)"
                                                  : "Predicted %Gmm");
}

// ------------------------------------------------------------------ design

void design_study(SectionWriter& w) {
  const auto in = load(w);
  const auto& p = in.p;
  const auto& s = in.s;
  if (s.has("group")) require_column(in, "group", p.text(s, "group"));
  design::Request r;
  const auto set = with_context(in, "data", [&] { return io::gradations_from_table(in.table, p.text(s, "group")); });
  r.stockpiles = set.gradations;
  r.gsb = set.gsb;
  r.bounds = study_bounds(in, r.stockpiles);
  if (s.has("limits")) {
    const auto t = io::read_csv_file(read_input(w, "limits").string());
    r.limits = with_context(in, "limits", [&] { return io::gradation_limits(t); });
  }
  r.nmas_mm = p.number(s, "nmas_mm");
  r.gb = *p.number(s, "gb");
  r.pb_levels_pct = p.numbers(s, "pb_pct");
  r.gse = p.number(s, "gse");
  r.measured_gmm = p.number(s, "gmm");
  r.measured_pb_pct = p.number(s, "gmm_pb_pct");
  if (r.gse && r.measured_gmm)
    throw InputError(fmt::format("{}: give gse or a measured gmm (with gmm_pb_pct), not both", p.where(s, "gmm")));
  if (r.measured_gmm && !r.measured_pb_pct)
    throw InputError(fmt::format("{}: gmm needs gmm_pb_pct, the binder content it was measured at", p.where(s, "gmm")));
  if (r.measured_pb_pct && !r.measured_gmm)
    throw InputError(fmt::format("{}: gmm_pb_pct is the binder content of a measured gmm: give gmm", p.where(s, "gmm_pb_pct")));
  r.levels.traffic_esals_million = p.number(s, "traffic_million_esals");
  auto integer = [&](const char* key) {
    const auto v = p.number(s, key);
    return v ? std::optional<int>(static_cast<int>(*v)) : std::nullopt;
  };
  r.levels.ninitial = integer("ninitial");
  r.levels.ndesign = integer("ndesign");
  r.levels.nmax = integer("nmax");
  if (auto v = p.number(s, "target_va_pct")) r.target_va_pct = *v;
  if (auto v = integer("candidates")) r.candidates = *v;
  if (auto v = integer("specimens")) r.specimens = *v;
  if (auto v = p.number(s, "seed")) r.seed = static_cast<std::uint64_t>(*v);
  if (auto v = p.number(s, "sample_seed")) r.sample_seed = static_cast<std::uint64_t>(*v);
  if (auto v = p.number(s, "coarse_cut_mm")) r.coarse_cut_mm = *v;
  if (auto v = integer("particles")) {  // else the default mould (the calibration's, in d_max)
    if (*v < 20) throw InputError(fmt::format("{}: particles must be at least 20", p.where(s, "particles")));
    r.dem.particles = static_cast<std::size_t>(*v);
  }
  const std::string shape = choice(in, "shape", {"composite", "sphere"});
  r.dem.shape = dem::parse_shape(shape);

  // The library names the request's fields: point at the project file's key instead.
  static const std::vector<std::pair<std::string, std::string>> fields = {
      {"pb_levels_pct", "pb_pct"},   {"measured_gmm", "gmm"},    {"measured_pb_pct", "gmm_pb_pct"},
      {"gse", "gse"},                {"gb", "gb"},               {"nmas_mm", "nmas_mm"},
      {"bounds", "bounds"},          {"target_va_pct", "target_va_pct"}, {"candidates", "candidates"},
      {"specimens", "specimens"},    {"limits", "limits"}};
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::size_t finished = 0;
  const auto res = [&] {
    try {
      const auto plan = design::make_plan(r);  // the task count, for the progress and the concurrency
      const std::size_t total = static_cast<std::size_t>(r.candidates) * plan.pb_levels_pct.size() *
                                static_cast<std::size_t>(std::max(1, r.specimens));
      tasks::Options to;
      to.concurrent = tasks::concurrent_tasks(total, r.dem.threads, cores);
      to.on_finished = [&](std::size_t, const tasks::Output&) {
        w.progress(fmt::format("{}: DEM task {}/{}", s.id, ++finished, total));
      };
      return design::run(r, to);
    } catch (const Error& e) {
      const std::string m = e.what();
      for (const auto& [field, key] : fields)
        if (m.rfind(field + ":", 0) == 0 && s.has(key)) rethrow_with_message(e, fmt::format("{}: {}", p.where(s, key), m));
      rethrow_with_message(e, fmt::format("{} (design): {}", p.where(s.line), m));
    }
  }();
  report::DesignRunInfo info;
  info.input = in.file;
  info.tasks_run = res.tasks;
  info.jobs = tasks::concurrent_tasks(res.tasks, r.dem.threads, cores);
  auto doc = report::design_document(r, res, info);
  for (auto& line : doc.preamble) {
    if (line.rfind("mixtool ", 0) == 0) line.erase(0, 8);  // "design: FILE ..." as the section's first line
    w.paragraph(line);
  }
  for (auto& t : doc.tables) {
    const std::string id = s.id + "_" + t.id.substr(t.id.find('_') + 1);  // design_ranking -> ID_ranking
    t.id = id;
    w.table(std::move(t), id);
  }
  for (auto& f : report::design_figures(r, res)) {
    const std::string name = f.name.substr(f.name.find('_') + 1);
    const std::string caption = name == "gradations" ? "The candidate blends on the 0.45-power chart, with the limits"
                                : name == "pb_va"    ? fmt::format("Predicted air voids at Ndesign against Pb; target {:g} %", r.target_va_pct)
                                                     : "Predicted %Gmm(N) of every candidate and Pb (mean of the specimens)";
    w.figure(f.figure, s.id + "_" + name, caption);
  }
  std::size_t passing = 0;
  for (const auto& c : res.candidates) passing += c.optimum && c.optimum->passes;
  const auto& best = res.candidates.front();
  if (best.optimum)
    w.finding(fmt::format("{}: {} of {} candidates meet every criterion; best {} ({}) at Pb {:.2f} % for {:g} % air voids{}{}",
                          s.id, passing, res.candidates.size(), best.candidate.name, best.candidate.origin,
                          best.optimum->pb_pct, r.target_va_pct, best.optimum->passes ? "" : " (fails criteria)",
                          best.tied_with.empty() ? "" : fmt::format(", tied with {}", fmt::join(best.tied_with, ", "))));
}

}  // namespace mix::report::detail
