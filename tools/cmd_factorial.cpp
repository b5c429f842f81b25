// mixtool anova --factors: factorial ANOVA per response with Type I/II/III sums of
// squares, Shapiro-Wilk on the residuals, simple-effects Tukey and residual figures.
#include "cmd_factorial.hpp"

#include <boost/math/distributions/normal.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "mix/error.hpp"
#include "mix/io/figure.hpp"
#include "mix/stats/cld.hpp"
#include "mix/stats/factorial.hpp"
#include "mix/stats/normality.hpp"

namespace mixtool {
namespace {

using mix::io::Cell;
using mix::io::json_number;

std::string file_part(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return out;
}

// Residuals against fitted values, and the normal Q-Q plot of the residuals.
void write_residual_figures(const std::string& stem, const std::string& response, const mix::stats::FactorialAnova& a,
                            const std::vector<std::string>& formats, mix::io::Document& doc, nlohmann::json& j) {
  mix::io::Figure rf;
  rf.title = "Residuals vs fitted: " + response;
  rf.xlabel = "Fitted " + response;
  rf.ylabel = "Residual " + response;
  mix::io::Series pts;
  pts.style = "points";
  pts.x = a.fitted;
  pts.y = a.residuals;
  rf.series.push_back(pts);
  mix::io::Series zero;
  zero.style = "lines";
  zero.dash = "2";
  const auto [lo, hi] = std::minmax_element(a.fitted.begin(), a.fitted.end());
  zero.x = {*lo, *hi};
  zero.y = {0, 0};
  rf.series.push_back(zero);
  rf.key = "off";
  // Q-Q: sorted standardised residuals against normal quantiles (Blom, as R's qqnorm
  // for n > 10 uses ppoints: (i - 3/8) / (n + 1/4)).
  std::vector<double> r = a.residuals;
  std::sort(r.begin(), r.end());
  const double n = double(r.size());
  const double s = std::sqrt(a.ms_residual);
  mix::io::Figure qf;
  qf.title = "Normal Q-Q plot of residuals: " + response;
  qf.xlabel = "Theoretical quantile (standard normal)";
  qf.ylabel = "Standardised residual (residual / sqrt(MS residual))";
  mix::io::Series q;
  q.style = "points";
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double p = n <= 10 ? (double(i + 1) - 0.375) / (n + 0.25) : (double(i + 1) - 0.5) / n;
    q.x.push_back(boost::math::quantile(boost::math::normal_distribution<double>(), p));
    q.y.push_back(r[i] / s);
  }
  qf.series.push_back(q);
  mix::io::Series line;
  line.style = "lines";
  line.dash = "2";
  line.x = {q.x.front(), q.x.back()};
  line.y = line.x;
  qf.series.push_back(line);
  qf.key = "off";
  nlohmann::json files = nlohmann::json::array();
  for (const auto& [fig, tag] : {std::pair{&rf, "residuals_fitted"}, std::pair{&qf, "residuals_qq"}}) {
    const auto out = mix::io::write_figure(*fig, std::filesystem::path(stem + "_" + file_part(response) + "_" + tag), formats);
    for (const auto& img : out.images) {
      files.push_back(img.string());
      doc.notes.push_back(fmt::format("figure: {} (gnuplot script {})", img.string(), out.script.string()));
    }
  }
  j["figures"] = files;
}

}  // namespace

void add_factorial_options(CLI::App* cmd, FactorialCliOptions& f) {
  cmd->add_option("--factors", f.factors,
                  "Factorial ANOVA: factor columns, comma-separated (e.g. mix,temperature_C); all interactions");
  cmd->add_option("--ss-type", f.ss_type, "With --factors: sums of squares Type 1 (sequential, R's aov), 2 or 3 "
                                          "(car::Anova, sum-to-zero contrasts)")
      ->capture_default_str();
  cmd->add_flag("--additive", f.additive, "With --factors: main effects only, no interactions");
  cmd->add_flag("--simple-effects", f.simple_effects,
                "With two --factors: Tukey comparisons of each factor's levels within each level of the other");
  cmd->add_option("--residual-figures", f.residual_figures,
                  "With --factors: write residuals-vs-fitted and normal Q-Q figures as STEM_RESPONSE_*");
  cmd->add_option("--figure-format", f.figure_formats, "Figure formats: svg, png, pdf (comma list)")
      ->capture_default_str();
}

void run_factorial(const StatsOptions& o, const FactorialCliOptions& f) {
  if (f.ss_type < 1 || f.ss_type > 3) throw mix::InputError(fmt::format("--ss-type must be 1, 2 or 3, not {}", f.ss_type));
  if (o.summary) throw mix::InputError("--factors needs raw observations; --summary is for one-way ANOVA");
  if (!o.by.empty()) throw mix::InputError("--by is not used with --factors (list every factor in --factors)");
  if (!o.group.empty()) throw mix::InputError("--group is not used with --factors (list every factor in --factors)");
  const auto formats = mix::io::figure_formats(f.figure_formats);
  auto names = split_list(f.factors);
  if (names.size() < 2) throw mix::InputError("--factors needs at least 2 columns (use --group for one factor)");
  if (names.size() > 8) throw mix::InputError(fmt::format("--factors: at most 8 factors, got {}", names.size()));
  const auto t = load_table(o.in);
  std::vector<std::size_t> fcols;
  for (const auto& n : names) {
    const std::size_t c = t.column_index(n);
    if (std::find(fcols.begin(), fcols.end(), c) != fcols.end())
      throw mix::InputError(fmt::format("--factors: column '{}' is listed twice", n));
    fcols.push_back(c);
  }
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = t.columns[fcols[i]].name;  // as the file spells them
  mix::io::RoleRequest req;
  req.group = names[0];
  req.by = std::vector<std::string>(names.begin() + 1, names.end());
  req.responses = split_list(o.value);
  const auto roles = mix::io::infer_roles(t, req);
  if (roles.responses.empty())
    throw mix::InputError(fmt::format("{}: no numeric response column found (columns: {})", t.source,
                                      fmt::join(t.names(), ", ")));
  const auto type = static_cast<mix::stats::SsType>(f.ss_type);
  mix::io::Document doc;
  doc.preamble.push_back(fmt::format("mixtool anova: {}", t.source));
  std::vector<std::string> rn;
  for (auto c : roles.responses) rn.push_back(t.columns[c].name);
  doc.preamble.push_back(fmt::format("factors: {}; responses: {}; Type {} sums of squares{}", fmt::join(names, " x "),
                                     fmt::join(rn, ", "), mix::stats::ss_type_name(type),
                                     f.additive ? "; additive model (no interactions)" : ""));
  doc.json["source"] = t.source;
  doc.json["factors"] = names;
  doc.json["ss_type"] = f.ss_type;
  doc.json["analyses"] = nlohmann::json::array();
  mix::io::TextTable csv;
  csv.id = "anova_terms";  // the file name with -o DIR/
  csv.header = {"response", "term", "df", "ss", "ms", "f", "p_value"};
  // --simple-effects: a second CSV table, one row per pair, the level compared at in its
  // factor's own column (the other factor's cell empty).
  mix::io::TextTable csv_effects;
  csv_effects.id = "simple_effects";
  csv_effects.header = {"response", "of"};
  for (const auto& n : names) csv_effects.header.push_back(n);
  for (const char* h : {"a", "b", "diff", "lwr", "upr", "p_adj", "significant"}) csv_effects.header.push_back(h);
  for (auto resp : roles.responses) {
    const auto& col = t.columns[resp];
    std::vector<std::size_t> cols = fcols;
    cols.push_back(resp);
    const auto rows = usable_rows(t, cols, o.in);
    std::vector<mix::stats::Factor> factors;
    for (std::size_t i = 0; i < fcols.size(); ++i) {
      auto g = mix::io::group_codes(t, fcols[i], rows);
      factors.push_back({names[i], std::move(g.levels), std::move(g.code)});
    }
    std::vector<double> y;
    y.reserve(rows.size());
    for (auto r : rows) {
      if (!std::isfinite(col.deviation[r]))
        throw mix::InputError(fmt::format("{}: not a finite number ({})", t.where(r, resp), col.text(r)));
      y.push_back(col.deviation[r]);
    }
    mix::stats::FactorialAnova a;
    try {
      a = mix::stats::factorial_anova(y, factors, {type, !f.additive, o.alpha}, col.offset);
    } catch (const mix::Error& e) {
      mix::rethrow_with_message(e, fmt::format("{}: {}: {}", t.source, col.name, e.what()));
    }
    const auto sw = mix::stats::shapiro_wilk(a.residuals);
    mix::io::TextTable table;
    table.title = fmt::format("Factorial ANOVA (Type {} SS): {}", mix::stats::ss_type_name(type), col.name);
    table.header = {"Source of Variation", "df", "SS", "MS", "F", "P-value"};
    nlohmann::json jt = nlohmann::json::array();
    for (const auto& term : a.terms) {
      table.rows.push_back({term.name, Cell::integer((long long)term.df), Cell::sig(term.ss, 8), Cell::sig(term.ms, 8),
                            Cell::fixed(term.f, 3), Cell::sci(term.p, 2)});
      jt.push_back({{"term", term.name}, {"df", (long long)term.df}, {"ss", json_number(term.ss)},
                    {"ms", json_number(term.ms)}, {"f", json_number(term.f)}, {"p", json_number(term.p)}});
      csv.rows.push_back({col.name, term.name, Cell::integer((long long)term.df), Cell::sig(term.ss, 17),
                          Cell::sig(term.ms, 17), Cell::sig(term.f, 17), Cell::sig(term.p, 17)});
    }
    table.rows.push_back({"Residuals", Cell::integer((long long)a.df_residual), Cell::sig(a.ss_residual, 8),
                          Cell::sig(a.ms_residual, 8), "", ""});
    csv.rows.push_back({col.name, "Residuals", Cell::integer((long long)a.df_residual), Cell::sig(a.ss_residual, 17),
                        Cell::sig(a.ms_residual, 17), "", ""});
    table.notes.push_back(fmt::format("n = {}; {}{}", a.n, a.balanced ? "balanced" : "unbalanced",
                                      a.empty_cells ? fmt::format(", {} empty cell(s)", a.empty_cells) : ""));
    table.notes.push_back(fmt::format("Shapiro-Wilk test of the residuals: W = {:.4f}, p = {:.3g}{}", sw.w, sw.p,
                                      sw.p < o.alpha ? " -- the residuals depart from normality" : ""));
    nlohmann::json j = {{"response", col.name},
                        {"n", a.n},
                        {"balanced", a.balanced},
                        {"empty_cells", a.empty_cells},
                        {"ss_type", f.ss_type},
                        {"additive", f.additive},
                        {"terms", jt},
                        {"residual",
                         {{"df", (long long)a.df_residual}, {"ss", json_number(a.ss_residual)}, {"ms", json_number(a.ms_residual)}}},
                        {"shapiro_wilk", {{"w", json_number(sw.w)}, {"p", json_number(sw.p)}, {"n", sw.n}}},
                        {"alpha", o.alpha}};
    doc.tables.push_back(std::move(table));
    if (f.simple_effects) {
      if (factors.size() != 2) throw mix::InputError("--simple-effects needs exactly two --factors");
      nlohmann::json js = nlohmann::json::array();
      for (std::size_t of = 0; of < 2; ++of) {
        for (const auto& e : mix::stats::simple_effects_tukey(y, factors, of, 1 - of, a, col.offset, col.decimals)) {
          const auto& r = e.tukey;
          const std::size_t k = r.groups.size();
          const auto cld = mix::stats::compact_letter_display(r);
          mix::io::TextTable st;
          st.title = fmt::format("Simple effects, Tukey HSD of {} at {} = {}: {}", e.of_factor, e.at_factor, e.at_level,
                                 col.name);
          st.header = {"Pair", "diff", "lwr", "upr", "p adj", "Significant"};
          nlohmann::json jp = nlohmann::json::array();
          for (const auto& p : r.pairs) {
            st.rows.push_back({r.groups[p.a].name + "-" + r.groups[p.b].name, Cell::sig(p.diff, 5), Cell::sig(p.lwr, 5),
                               Cell::sig(p.upr, 5), Cell::fixed(p.p_adj, 4), p.significant ? "yes" : "no"});
            std::vector<Cell> row = {col.name, e.of_factor};
            for (const auto& n : names) row.push_back(n == e.at_factor ? Cell(e.at_level) : Cell::missing());
            for (Cell c : {Cell(r.groups[p.a].name), Cell(r.groups[p.b].name), Cell::sig(p.diff, 17),
                           Cell::sig(p.lwr, 17), Cell::sig(p.upr, 17), Cell::sig(p.p_adj, 17),
                           Cell(p.significant ? "true" : "false")})
              row.push_back(c);
            csv_effects.rows.push_back(std::move(row));
            jp.push_back({{"a", r.groups[p.a].name}, {"b", r.groups[p.b].name}, {"diff", json_number(p.diff)},
                          {"lwr", json_number(p.lwr)}, {"upr", json_number(p.upr)}, {"p_adj", json_number(p.p_adj)},
                          {"significant", p.significant}});
          }
          std::vector<std::string> lt;
          nlohmann::json jl = nlohmann::json::object();
          for (std::size_t g = 0; g < k; ++g) {
            lt.push_back(r.groups[g].name + " " + cld.letters[g]);
            jl[r.groups[g].name] = cld.letters[g];
          }
          st.notes.push_back(fmt::format("MS residual = {:.6g} on {:g} df (full model); letters: {}", a.ms_residual,
                                         a.df_residual, fmt::join(lt, ", ")));
          js.push_back({{"of", e.of_factor}, {"at", {{e.at_factor, e.at_level}}}, {"pairs", jp}, {"letters", jl}});
          doc.tables.push_back(std::move(st));
        }
      }
      j["simple_effects"] = js;
    }
    if (!f.residual_figures.empty()) write_residual_figures(f.residual_figures, col.name, a, formats, doc, j);
    doc.json["analyses"].push_back(j);
  }
  if (mix::io::parse_format(o.out.format) == mix::io::Format::csv) {
    doc.tables = {csv};
    if (f.simple_effects) doc.tables.push_back(std::move(csv_effects));
  }
  emit(doc, o.out);
}

}  // namespace mixtool
