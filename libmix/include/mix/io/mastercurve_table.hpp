#pragma once
// Master-curve points (mix::mastercurve::Point) from a tidy table read by mix::io: the
// reader of `mixtool mastercurve` and the report.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mix/io/csv.hpp"
#include "mix/mastercurve.hpp"

namespace mix::io {

// Columns: temperature_C; frequency_Hz (|E*|) or time_s (creep); the modulus as
// estar_GPa | estar_MPa | stiffness_GPa | stiffness_MPa; optional mix (one curve per
// mix, in order of first appearance); other columns (replicate, n, ...) are ignored.
struct MastercurveSet {
  std::string mix;                     // "all" without a mix column
  std::vector<mastercurve::Point> points;
  std::vector<std::uint32_t> lines;    // file line of each point
};

struct MastercurveTable {
  bool creep = false;
  std::string unit;                    // "GPa", "MPa", "ksi" or "psi" (the modulus column's suffix)
  std::string modulus_column, x_column;
  std::vector<MastercurveSet> sets;
  std::size_t dropped = 0;             // incomplete rows skipped (drop_missing)
};

// InputError naming file:line:field for missing columns, empty cells (unless
// drop_missing) and non-positive frequency/time/modulus.
MastercurveTable mastercurve_points_from_table(const Table& table, bool drop_missing = false);

}  // namespace mix::io
