#pragma once
// Gyratory compaction tables as laboratories write them, brought to the long form the
// compaction command reads (one row per specimen and gyration, heights in mm):
// - heights in inches (a `height_in` column) are converted to millimetres (x 25.4);
// - a wide table — a gyration column and one height column per specimen, named
//   `<specimen>_height_mm` or `<specimen>_height_in` (or `height_mm_<specimen>`,
//   `height_in_<specimen>`) — becomes one row per specimen and gyration, with the
//   columns specimen, gyration and height_mm; each row keeps its file line for messages.
// A table in neither form is returned as it is. What was done is added to `notes`.
#include <string>
#include <vector>

#include "mix/io/csv.hpp"

namespace mix::io {

inline constexpr double mm_per_inch = 25.4;  // exact, by definition of the inch

Table compaction_long_form(const Table& t, std::vector<std::string>& notes);

// A measured compaction curve, `gyration, percent_gmm [, specimen ...]`: the rows of a
// gyration averaged (the mean over specimens), in ascending N. InputError naming the
// cell for a missing value, a gyration that is not a whole number >= 1, or a %Gmm
// outside (0, 100]; a missing column as numeric_column.
struct MeasuredCurve {
  std::vector<int> gyration;
  std::vector<double> percent_gmm;
};
MeasuredCurve measured_curve(const Table& t);

}  // namespace mix::io
