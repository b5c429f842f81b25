#pragma once
// The one-way analyses a table asks for — `mixtool anova FILE` and `mixtool tukey
// FILE` — planned from the table alone: which column is the group, which are strata
// and responses (mix/io/roles.hpp), whether the rows are raw observations or one row
// per group of summary statistics (n, mean, SD or CV), and one analysis per response
// and stratum with its groups and its ANOVA — computed once here, or the reason it
// cannot be (the other analyses still run).
//
// Summary-shaped tables are recognised by name: a column of group sizes (`n`) and a
// mean column `<stem>_mean` paired with one spread column `<prefix>_sd[_<unit>]`,
// `<prefix>_cv_pct` or `<prefix>_cv`, where the prefix is the stem or the stem without
// its trailing unit words (`stiffness_60s_GPa_mean` pairs `stiffness_60s_cv_pct`).
// A table without such a pair is raw.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/roles.hpp"
#include "mix/stats/anova.hpp"

namespace mix::io {

// One response given as per-group summary statistics, by column name.
struct SummaryColumns {
  std::string mean;            // group means
  std::string spread;          // SD (in the mean's unit) or CV
  std::string n;               // group sizes
  bool spread_is_cv = false;   // spread is a coefficient of variation in % of |mean|
};

enum class InputShape { automatic, raw, summary };

struct OneWayRequest {
  std::optional<std::string> group;             // nullopt: inferred
  std::vector<std::string> responses;           // raw input; empty: every numeric response
  std::optional<std::vector<std::string>> by;   // nullopt: inferred; empty: no strata
  InputShape shape = InputShape::automatic;     // automatic: summary when columns pair by name
  std::vector<SummaryColumns> summary;          // summary input; empty: paired by name
  stats::SdType sd_type = stats::SdType::sample;  // how the summary SDs/CVs were computed
  double alpha = 0.05;
  bool drop_missing = false;                    // rows with a missing response are dropped
};

struct OneWayAnalysis {
  std::string response;                                     // column name (the mean column for summaries)
  std::vector<std::pair<std::string, std::string>> strata;  // column, value
  std::vector<stats::GroupSummary> groups;                  // n, mean, sample SD
  // Raw input only: centred values and group codes (for Brown–Forsythe). When every
  // row is used (no missing cells, no strata) they view the table's own columns,
  // otherwise own_values / own_codes. Moving keeps them valid (vector buffers move).
  std::span<const double> values;
  std::span<const std::uint32_t> codes;
  std::vector<double> own_values;
  std::vector<std::uint32_t> own_codes;
  double offset = 0;
  bool raw = true;
  std::optional<stats::AnovaTable> anova;  // the one-way ANOVA; empty when it cannot be computed:
  std::string problem;                     // then why (the library's message)
  ExitCode problem_code = ExitCode::ok;

  OneWayAnalysis() = default;
  OneWayAnalysis(OneWayAnalysis&&) = default;
  OneWayAnalysis& operator=(OneWayAnalysis&&) = default;
  OneWayAnalysis(const OneWayAnalysis&) = delete;
  OneWayAnalysis& operator=(const OneWayAnalysis&) = delete;
};

struct OneWayPlan {
  ColumnRoles roles;                     // responses: the mean columns for summary input
  bool summary = false;                  // rows are group summaries
  bool detected = false;                 // summary recognised by column names (not requested)
  std::vector<SummaryColumns> pairs;     // summary input: the columns used, per response
  stats::SdType sd_type = stats::SdType::sample;
  std::vector<OneWayAnalysis> analyses;  // strata (outer) x responses (inner)
  std::vector<std::string> description;  // "group: mix; strata: ...; responses: ...", "ignored: ...", "summary input: ..."
  std::vector<std::string> notes;        // e.g. rows dropped for missing values
};

// Throws InputError for what is wrong with the table or the request (a missing column,
// a bad cell named by file, line and column, a group twice in one stratum); an
// analysis whose statistics cannot be computed carries its `problem` instead.
OneWayPlan plan_one_way(const Table& t, const OneWayRequest& request);

// The summary pairs recognised by name (see above); empty when there is no `n` column
// or no pair.
std::vector<SummaryColumns> summary_columns_by_name(const Table& t);

// One summary row's mean and spread as the plan reads them, for callers that build their
// own GroupSummary (the report's chapter tables): the mean of row `r` with the reader's
// exact centring (mean, offset, centred and, for an exact decimal, exact_units/count/
// decimals, so differences of means print as decimals); and the SD as CV % x |mean| / 100
// with one rounding when both are exact decimals (14 % of 1.55 is 0.217).
void set_summary_mean(stats::GroupSummary& g, const Column& mean, std::size_t r);
double sd_from_cv(const Column& cv, const Column& mean, std::size_t r);
// g.sd from an SD column, or from a CV column (% of |mean|) as sd_from_cv, with
// g.sd_units / g.sd_decimals when that SD is an exact decimal (the exact sums of squares
// of one_way_anova_summary); g.sd_population is left to the caller.
void set_summary_sd(stats::GroupSummary& g, const Column& spread, bool is_cv, const Column& mean, std::size_t r);

}  // namespace mix::io
