#pragma once
// Specimens from a table read by mix::io (the CLI and the report): the columns that
// hold each mix::volumetrics::SpecimenInput field, and the inputs of one row.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mix/io/csv.hpp"
#include "mix/volumetrics.hpp"

namespace mix::io {

// Column names accepted for each field, compared without regard to case, the
// datasets' names first: the SpecimenInput values (vtm_pct is va_pct) and, for the
// criteria, nmas_mm and traffic_million_esals.
const std::vector<std::pair<std::string, std::vector<std::string>>>& specimen_column_aliases();

// Field -> column index, for every field that has a column: the first of its names
// that is a column, the leftmost such column. The cells are not looked at.
using SpecimenColumns = std::map<std::string, std::size_t>;
SpecimenColumns specimen_columns(const Table& t);

// The number in `row` for `field`; nullopt when the field has no column, its column
// is not numeric or the cell is empty.
std::optional<double> specimen_cell(const Table& t, const SpecimenColumns& columns, const std::string& field,
                                    std::size_t row);

// The measured inputs and stated values of one row; the name and gse_from_gmm_first
// are left to the caller.
volumetrics::SpecimenInput specimen_input(const Table& t, const SpecimenColumns& columns, std::size_t row);

}  // namespace mix::io
