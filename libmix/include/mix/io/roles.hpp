#pragma once
// Which columns of a tidy table are the group, the strata, the responses, and
// which are identifiers to ignore — so that `mixtool anova FILE` needs no options.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mix/io/csv.hpp"

namespace mix::io {

struct ColumnRoles {
  std::size_t group = 0;
  std::vector<std::size_t> strata;
  std::vector<std::size_t> responses;
  std::vector<std::pair<std::size_t, std::string>> ignored;  // column, why
};

struct RoleRequest {
  std::optional<std::string> group;            // --group
  std::vector<std::string> responses;          // --value (empty = infer)
  std::optional<std::vector<std::string>> by;  // --by (nullopt = infer)
  std::vector<std::string> reserved;           // columns used otherwise (summary mean/sd/n)
};

// Rules when not given: the group is the first text column; further text columns
// are strata; a numeric column whose few distinct values all occur in every group
// is a stratum when its cells hold several rows each, an identifier when each
// group has each value once (replicate numbers); columns named like identifiers
// (id, replicate, rep, specimen, sample, run, n) and constant columns are ignored;
// a numeric column with one value in each group (some group having several rows) is a
// descriptor of the group (a PG grade, an NMAS), ignored; every other numeric column is
// a response. `by` given as an empty list: no strata (text and factor-like columns are
// ignored). A numeric column (not an identifier) with a
// cell that is not a finite number ("inf") is an InputError naming that cell.
ColumnRoles infer_roles(const Table& t, const RoleRequest& request);

// One stratum: the rows that share the strata columns' values.
struct Stratum {
  std::vector<std::pair<std::string, std::string>> values;  // column name, value text
  std::vector<std::size_t> rows;
};
std::vector<Stratum> split_strata(const Table& t, const std::vector<std::size_t>& strata_columns);

}  // namespace mix::io
