// mixtool pearson: correlation matrix (Pearson or Spearman) with n and p per pair.
#include <fmt/format.h>

#include <cmath>

#include "cli_common.hpp"
#include "mix/error.hpp"
#include "mix/stats/correlation.hpp"

namespace mixtool {
namespace {

using mix::io::Cell;

struct PearsonOptions {
  InputOptions in;
  OutputOptions out;
  std::string columns;
  bool spearman = false;
};

void run(const PearsonOptions& o) {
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
  const auto method = o.spearman ? mix::stats::CorrelationMethod::spearman : mix::stats::CorrelationMethod::pearson;
  const auto m = [&] {
    try {
      return mix::stats::correlation_matrix(vars, names, method);
    } catch (const mix::Error& e) {
      throw mix::Error(fmt::format("{}: {}", t.source, e.what()), e.code());
    }
  }();
  const std::size_t k = names.size();

  mix::io::Document doc;
  const std::string what = o.spearman ? "Spearman rank correlation" : "Pearson correlation";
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
  doc.tables = {r, p};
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
  csv.header = {"row", "column", "r", "n", "p"};
  for (std::size_t i = 0; i < k; ++i) {
    nlohmann::json a = nlohmann::json::array(), b = nlohmann::json::array(), c = nlohmann::json::array();
    for (std::size_t j = 0; j < k; ++j) {
      a.push_back(mix::io::json_number(m.r(i, j)));
      b.push_back(mix::io::json_number(m.p(i, j)));
      c.push_back(m.n(i, j));
      if (j <= i)
        csv.rows.push_back({names[i], names[j], Cell::sig(m.r(i, j), 17), Cell::integer(m.n(i, j)), Cell::sig(m.p(i, j), 17)});
    }
    jr.push_back(a);
    jp.push_back(b);
    jn.push_back(c);
  }
  doc.json = {{"source", t.source}, {"method", o.spearman ? "spearman" : "pearson"}, {"columns", names},
              {"r", jr}, {"p", jp}, {"n", jn}};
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
  cmd->add_flag("--spearman", o->spearman, "Spearman rank correlation instead of Pearson");
}

}  // namespace mixtool
