#pragma once
// What `mixtool anova` and `mixtool tukey` share: the column selectors, raw or
// summary input, and the list of analyses (one per response and stratum).
#include <CLI/CLI.hpp>

#include <optional>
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

void add_stats_options(CLI::App* cmd, StatsOptions& o);

struct Analysis {
  std::string response;                                       // column name
  std::vector<std::pair<std::string, std::string>> strata;    // column, value
  std::vector<mix::stats::GroupSummary> groups;
  // Raw input only: centred values and group codes (for Brown–Forsythe).
  std::vector<double> values;
  std::vector<std::uint32_t> codes;
  double offset = 0;
  bool raw = true;
};

struct Plan {
  mix::io::Table table;
  mix::io::ColumnRoles roles;
  std::vector<Analysis> analyses;
  std::vector<std::string> description;  // "group: mix; strata: ...; responses: ..."
};

Plan plan_analyses(const StatsOptions& o);
// ANOVA of one analysis (raw or summary).
mix::stats::AnovaTable run_anova(const Analysis& a, const StatsOptions& o);
std::string strata_label(const Analysis& a);
nlohmann::json strata_json(const Analysis& a);

}  // namespace mixtool
