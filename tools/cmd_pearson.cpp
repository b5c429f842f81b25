// mixtool pearson: correlation matrix (Pearson, Spearman or Kendall) with n and p per
// pair as R's cor.test gives them, Fisher-z intervals for Pearson's r, and p adjusted
// across the matrix on request.
#include <fmt/format.h>

#include <cmath>

#include "cli_common.hpp"
#include "mix/error.hpp"
#include "mix/stats/correlation.hpp"
#include "mix/stats/p_adjust.hpp"

namespace mixtool {
namespace {

using mix::io::Cell;

struct PearsonOptions {
  InputOptions in;
  OutputOptions out;
  std::string columns;
  bool spearman = false;
  std::string method;          // pearson | spearman | kendall ("" = pearson, or spearman with --spearman)
  double conf_level = 0.95;
  std::string adjust = "none";
};

mix::stats::CorrelationMethod parse_method(const PearsonOptions& o) {
  using M = mix::stats::CorrelationMethod;
  if (o.spearman && !o.method.empty() && o.method != "spearman")
    throw mix::InputError(fmt::format("--spearman contradicts --method {}", o.method));
  if (o.spearman || o.method == "spearman") return M::spearman;
  if (o.method.empty() || o.method == "pearson") return M::pearson;
  if (o.method == "kendall") return M::kendall;
  throw mix::InputError(fmt::format("--method must be 'pearson', 'spearman' or 'kendall', not '{}'", o.method));
}

void run(const PearsonOptions& o) {
  const auto method = parse_method(o);
  const auto adjust = mix::stats::parse_p_adjust(o.adjust, "--adjust");
  if (!(o.conf_level > 0 && o.conf_level < 1))
    throw mix::InputError(fmt::format("--conf-level must be between 0 and 1, not {}", o.conf_level));
  auto t = load_table(o.in);
  std::vector<std::size_t> cols;
  if (o.columns.empty()) {
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      if (t.columns[c].is_numeric() && !t.columns[c].bad_row) cols.push_back(c);
  } else {
    for (const auto& name : split_list(o.columns)) {
      mix::io::numeric_column(t, name);
      cols.push_back(t.column_index(name));
    }
  }
  if (cols.size() < 2)
    throw mix::InputError(fmt::format("{}: a correlation matrix needs at least 2 numeric columns", t.source));
  // Pairwise-complete: missing cells stay NaN (no --drop-missing needed).
  std::vector<std::vector<double>> vars;
  std::vector<std::string> names;
  for (auto c : cols) {
    vars.push_back(t.columns[c].deviation);  // centred: correlation is shift invariant
    names.push_back(t.columns[c].name);
  }
  const auto m = [&] {
    try {
      return mix::stats::correlation_matrix(vars, names, method, o.conf_level);
    } catch (const mix::Error& e) {
      mix::rethrow_with_message(e, fmt::format("{}: {}", t.source, e.what()));
    }
  }();
  const std::size_t k = names.size();

  mix::io::Document doc;
  const bool pearson = method == mix::stats::CorrelationMethod::pearson;
  const std::string what = pearson ? "Pearson correlation"
                           : method == mix::stats::CorrelationMethod::spearman ? "Spearman rank correlation"
                                                                               : "Kendall rank correlation (tau-b)";
  const Eigen::MatrixXd padj = adjust == mix::stats::PAdjust::none ? m.p : mix::stats::adjust_p(m, adjust);
  doc.preamble.push_back(fmt::format("mixtool pearson: {} ({})", t.source, what));
  mix::io::TextTable r, p;
  r.title = what + " coefficients (lower triangle)";
  p.title = "Two-sided p-values";
  r.header = p.header = {""};
  for (const auto& n : names) r.header.push_back(n), p.header.push_back(n);
  bool same_n = true;
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<Cell> rr{names[i]}, pr{names[i]};
    for (std::size_t j = 0; j < k; ++j) {
      if (j > i) {
        rr.push_back("");
        pr.push_back("");
        continue;
      }
      rr.push_back(Cell::fixed(m.r(i, j), 2));
      pr.push_back(i == j ? Cell("") : Cell::sig(m.p(i, j), 2));
      if (m.n(i, j) != m.n(0, 0)) same_n = false;
    }
    r.rows.push_back(rr);
    p.rows.push_back(pr);
  }
  if (same_n) r.notes.push_back(fmt::format("n = {} for every pair", m.n(0, 0)));
  if (!pearson) {
    bool any_exact = false, any_approx = false;
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = 0; j < i; ++j) (m.exact(i, j) ? any_exact : any_approx) = true;
    p.notes.push_back(method == mix::stats::CorrelationMethod::spearman
                          ? fmt::format("as R's cor.test: {}{}{}", any_exact ? "exact null distribution of S (n <= 9; AS 89 Edgeworth series above) for pairs without ties" : "",
                                        any_exact && any_approx ? "; " : "", any_approx ? "t approximation for pairs with ties (or n >= 1290)" : "")
                          : fmt::format("as R's cor.test: {}{}{}", any_exact ? "exact distribution of T for pairs without ties and n < 50" : "",
                                        any_exact && any_approx ? "; " : "", any_approx ? "normal approximation with tie correction otherwise" : ""));
  }
  doc.tables = {r, p};
  if (adjust != mix::stats::PAdjust::none) {
    mix::io::TextTable a;
    a.title = fmt::format("{}-adjusted p-values (over the {} distinct pairs)",
                          adjust == mix::stats::PAdjust::holm ? "Holm" : "Bonferroni", k * (k - 1) / 2);
    a.header = p.header;
    for (std::size_t i = 0; i < k; ++i) {
      std::vector<Cell> ar{names[i]};
      for (std::size_t j = 0; j < k; ++j) ar.push_back(j >= i ? Cell("") : Cell::sig(padj(i, j), 2));
      a.rows.push_back(ar);
    }
    doc.tables.push_back(a);
  }
  if (pearson) {
    mix::io::TextTable ci;
    ci.title = fmt::format("{:g}% confidence intervals of r (Fisher z)", 100 * o.conf_level);
    ci.header = p.header;
    for (std::size_t i = 0; i < k; ++i) {
      std::vector<Cell> cr{names[i]};
      for (std::size_t j = 0; j < k; ++j)
        cr.push_back(j >= i || std::isnan(m.lower(i, j))
                         ? Cell("")
                         : Cell(fmt::format("{:.2f} to {:.2f}", m.lower(i, j), m.upper(i, j))));
      ci.rows.push_back(cr);
    }
    ci.notes.push_back("no interval for n <= 3");
    doc.tables.push_back(ci);
  }
  if (!same_n) {
    mix::io::TextTable n;
    n.title = "Pairs used (pairwise-complete)";
    n.header = r.header;
    for (std::size_t i = 0; i < k; ++i) {
      std::vector<Cell> nr{names[i]};
      for (std::size_t j = 0; j < k; ++j) nr.push_back(j > i ? Cell("") : Cell::integer(m.n(i, j)));
      n.rows.push_back(nr);
    }
    doc.tables.push_back(n);
  }
  nlohmann::json jr = nlohmann::json::array(), jp = nlohmann::json::array(), jn = nlohmann::json::array();
  mix::io::TextTable csv;
  csv.id = "correlations";  // the file name with -o DIR/
  nlohmann::json jlo = nlohmann::json::array(), jhi = nlohmann::json::array(), jadj = nlohmann::json::array(),
                 jex = nlohmann::json::array();
  csv.header = {"row", "column", "r", "n", "p"};
  if (adjust != mix::stats::PAdjust::none) csv.header.push_back("p_adjusted");
  if (pearson) csv.header.insert(csv.header.end(), {"lower", "upper"});
  for (std::size_t i = 0; i < k; ++i) {
    nlohmann::json a = nlohmann::json::array(), b = nlohmann::json::array(), c = nlohmann::json::array();
    nlohmann::json lo = nlohmann::json::array(), hi = nlohmann::json::array(), ad = nlohmann::json::array(),
                   ex = nlohmann::json::array();
    for (std::size_t j = 0; j < k; ++j) {
      a.push_back(mix::io::json_number(m.r(i, j)));
      b.push_back(mix::io::json_number(m.p(i, j)));
      c.push_back(m.n(i, j));
      lo.push_back(i == j ? nlohmann::json(nullptr) : mix::io::json_number(m.lower(i, j)));
      hi.push_back(i == j ? nlohmann::json(nullptr) : mix::io::json_number(m.upper(i, j)));
      ad.push_back(mix::io::json_number(padj(i, j)));
      ex.push_back(m.exact(i, j) == 1);
      if (j <= i) {
        std::vector<Cell> row = {names[i], names[j], Cell::sig(m.r(i, j), 17), Cell::integer(m.n(i, j)),
                                 Cell::sig(m.p(i, j), 17)};
        if (adjust != mix::stats::PAdjust::none) row.push_back(Cell::sig(padj(i, j), 17));
        if (pearson) {
          row.push_back(i == j || std::isnan(m.lower(i, j)) ? Cell("") : Cell::sig(m.lower(i, j), 17));
          row.push_back(i == j || std::isnan(m.upper(i, j)) ? Cell("") : Cell::sig(m.upper(i, j), 17));
        }
        csv.rows.push_back(row);
      }
    }
    jr.push_back(a);
    jp.push_back(b);
    jn.push_back(c);
    jlo.push_back(lo);
    jhi.push_back(hi);
    jadj.push_back(ad);
    jex.push_back(ex);
  }
  doc.json = {{"source", t.source}, {"method", mix::stats::correlation_method_name(method)}, {"columns", names},
              {"r", jr}, {"p", jp}, {"n", jn}, {"p_exact", jex}};
  if (pearson) {
    doc.json["conf_level"] = o.conf_level;
    doc.json["lower"] = jlo;
    doc.json["upper"] = jhi;
  }
  if (adjust != mix::stats::PAdjust::none) {
    doc.json["adjust"] = o.adjust;
    doc.json["p_adjusted"] = jadj;
  }
  if (mix::io::parse_format(o.out.format) == mix::io::Format::csv) doc.tables = {csv};
  emit(doc, o.out);
}

}  // namespace

void register_pearson(CLI::App& app) {
  auto o = std::make_shared<PearsonOptions>();
  auto* cmd = add_table_command(app, "pearson",
                                "Correlation matrix with n and two-sided p for every pair (as Tables 5.44-5.45)", o->in,
                                o->out, [o] { run(*o); });
  cmd->add_option("--columns", o->columns, "Numeric columns to correlate, comma-separated (default: all numeric)");
  cmd->add_flag("--spearman", o->spearman, "Spearman rank correlation instead of Pearson (= --method spearman)");
  cmd->add_option("--method", o->method, "pearson (default), spearman or kendall (tau-b); p-values as R's cor.test");
  cmd->add_option("--conf-level", o->conf_level, "Pearson: level of the Fisher-z confidence intervals of r")
      ->capture_default_str();
  cmd->add_option("--adjust", o->adjust, "Adjust the p-values across the matrix: none, holm or bonferroni")
      ->capture_default_str();
}

}  // namespace mixtool
