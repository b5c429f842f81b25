#pragma once
// What `mixtool anova` and `mixtool tukey` share: the column selectors, raw or
// summary input, and the list of analyses (one per response and stratum).
#include <CLI/CLI.hpp>

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "mix/io/roles.hpp"
#include "mix/stats/anova.hpp"

namespace mixtool {

struct StatsOptions {
  InputOptions in;
  OutputOptions out;
  std::string group, value, by;
  double alpha = 0.05;
  bool summary = false;
  std::string mean, sd, cv, n, sd_type = "sample";
};

// The column selectors and summary-input options, after add_table_command's FILE,
// CSV and output options.
void add_stats_options(CLI::App* cmd, StatsOptions& o);

struct Analysis {
  std::string response;                                       // column name
  std::vector<std::pair<std::string, std::string>> strata;    // column, value
  std::vector<mix::stats::GroupSummary> groups;
  // Raw input only: centred values and group codes (for Brown–Forsythe). When every
  // row is used (no missing cells, no strata) they view the table's own columns;
  // otherwise they view own_values / own_codes. Moving an Analysis keeps them
  // valid (vector buffers move); it is not copyable.
  std::span<const double> values;
  std::span<const std::uint32_t> codes;
  std::vector<double> own_values;
  std::vector<std::uint32_t> own_codes;
  double offset = 0;
  bool raw = true;
  std::optional<mix::stats::AnovaTable> anova;  // computed while planning (raw input)

  Analysis() = default;
  Analysis(Analysis&&) = default;
  Analysis& operator=(Analysis&&) = default;
  Analysis(const Analysis&) = delete;
  Analysis& operator=(const Analysis&) = delete;
};

struct Plan {
  mix::io::Table table;
  mix::io::ColumnRoles roles;
  std::vector<Analysis> analyses;
  std::vector<std::string> description;  // "group: mix; strata: ...; responses: ..."
};

Plan plan_analyses(const StatsOptions& o);
// The document both commands fill: "mixtool COMMAND: FILE" and the plan's description
// before the tables; JSON with the source and an empty "analyses" array.
mix::io::Document plan_document(const std::string& command, const Plan& plan);
// ANOVA of one analysis (raw or summary).
mix::stats::AnovaTable run_anova(const Analysis& a, const StatsOptions& o);
std::string strata_label(const Analysis& a);
nlohmann::json strata_json(const Analysis& a);

}  // namespace mixtool
