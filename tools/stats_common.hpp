#pragma once
// What `mixtool anova` and `mixtool tukey` share: the column selectors, raw or
// summary input, and the list of analyses (one per response and stratum).
#include <CLI/CLI.hpp>

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "mix/io/analysis_plan.hpp"
#include "mix/io/roles.hpp"
#include "mix/stats/anova.hpp"

namespace mixtool {

struct StatsOptions {
  InputOptions in;
  OutputOptions out;
  std::string group, value, by;
  double alpha = 0.05;
  bool summary = false, raw = false;
  std::string mean, sd, cv, n, sd_type = "sample";
};

// The column selectors and summary-input options, after add_table_command's FILE,
// CSV and output options.
void add_stats_options(CLI::App* cmd, StatsOptions& o);

// One analysis (response x stratum) and the plan: mix/io/analysis_plan.hpp.
using Analysis = mix::io::OneWayAnalysis;

struct Plan {
  mix::io::Table table;
  mix::io::OneWayPlan one_way;
};

// Reads the table and plans the analyses (the options mapped onto a OneWayRequest).
Plan plan_analyses(const StatsOptions& o);
// The document both commands fill: "mixtool COMMAND: FILE" and the plan's description
// before the tables; JSON with the source and an empty "analyses" array.
mix::io::Document plan_document(const std::string& command, const Plan& plan);
// The analysis's ANOVA; its problem as a mix::Error naming the response and stratum.
const mix::stats::AnovaTable& run_anova(const Analysis& a);
// An analysis that cannot be computed: reported on stderr as an error, in the document
// (a note; in JSON an "analyses" entry with "error"), and the exit code set once the
// output is written. True when `a` was skipped.
bool skip_failed(const Analysis& a, mix::io::Document& doc);
std::string strata_label(const Analysis& a);
// `mixtool anova`'s output for one analysis (which must have an ANOVA): the group
// summary and the ANOVA table (its notes: the conclusion, Brown–Forsythe for raw
// input, Welch's ANOVA when `welch`), and its "analyses" entry in JSON.
struct AnovaOutput {
  mix::io::TextTable groups, table;
  nlohmann::json json;
};
AnovaOutput anova_output(const Analysis& a, bool welch);
nlohmann::json strata_json(const Analysis& a);

}  // namespace mixtool
