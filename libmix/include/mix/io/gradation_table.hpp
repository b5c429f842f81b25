#pragma once
// Gradations (mix::gradation::Gradation) from a table read by mix::io: the reader of
// `mixtool gradation`, `blend`, `design`, `dem predict --gradation` and the report.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mix/gradation.hpp"
#include "mix/io/csv.hpp"

namespace mix::io {

// Long format: a sieve column (`sieve_mm` in mm, or `sieve` with names such as #4 or
// 1/2in), `percent_passing`, and a group column (`stockpile`, `blend`, `gradation`,
// `mix`, `name`; or `group_column`) when the file holds several gradations; optional
// `weight` (per sieve) and `gsb`, `gsa` (per stockpile) columns. Wide format (no
// `percent_passing` column): a sieve column and one numeric column per gradation.
// Errors name file:line:field.
struct GradationSet {
  std::vector<gradation::Gradation> gradations;
  std::vector<std::vector<double>> weights;   // per gradation, sieve order; empty without `weight`
  std::vector<std::optional<double>> gsb, gsa;
  std::vector<std::uint32_t> first_line;      // file line of each gradation's first row
};
GradationSet gradations_from_table(const Table& t, const std::string& group_column = {});

// Explicit gradation limits (`mixtool design --limits`, the report's design study):
// columns `sieve_mm` (> 0), `min_pct`, `max_pct` (either may be empty, not both; min <=
// max). Errors name file:line:field.
std::vector<gradation::ControlPoint> gradation_limits(const Table& t);

}  // namespace mix::io
