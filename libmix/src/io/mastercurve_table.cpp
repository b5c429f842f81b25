#include "mix/io/mastercurve_table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <optional>

#include "mix/error.hpp"

namespace mix::io {

MastercurveTable mastercurve_points_from_table(const Table& t, bool drop_missing) {
  MastercurveTable out;
  const auto f_col = t.find("frequency_Hz");  // names match without regard to case
  const auto x_col = f_col ? f_col : t.find("time_s");
  if (!x_col)
    throw InputError(fmt::format("{}: needs a frequency_Hz column (|E*|) or a time_s column (creep stiffness); "
                                 "columns present: {}",
                                 t.source, fmt::join(t.names(), ", ")));
  out.creep = !f_col;
  out.x_column = out.creep ? "time_s" : "frequency_Hz";
  // The modulus in the unit its column's suffix names; the fit is in log10 of it, so
  // the results are in that unit too.
  const std::vector<std::string> candidates =
      out.creep ? std::vector<std::string>{"stiffness_GPa", "stiffness_MPa", "stiffness_ksi", "stiffness_psi"}
                : std::vector<std::string>{"estar_GPa", "estar_MPa", "estar_ksi", "estar_psi"};
  std::optional<std::size_t> y_col;
  for (const auto& c : candidates)
    if ((y_col = t.find(c))) {
      out.modulus_column = c;
      out.unit = c.substr(c.size() - 3);
      break;
    }
  if (!y_col)
    throw InputError(fmt::format("{}: needs a {} column (modulus in GPa, MPa, ksi or psi); columns present: {}",
                                 t.source, fmt::join(candidates, " / "), fmt::join(t.names(), ", ")));
  const std::size_t T_col = t.column_index("temperature_C");
  for (std::size_t c : {T_col, *x_col, *y_col}) numeric_column(t, t.columns[c].name);
  const auto mix_col = t.find("mix");
  std::vector<std::size_t> used{T_col, *x_col, *y_col};
  if (mix_col) used.push_back(*mix_col);
  const auto rows = complete_rows(t, used, drop_missing, &out.dropped);
  if (rows.empty()) throw InputError(fmt::format("{}: no complete data rows", t.source));

  std::vector<std::uint32_t> code(rows.size(), 0);
  std::vector<std::string> levels{"all"};
  if (mix_col) {
    auto g = group_codes(t, *mix_col, rows);
    code = g.code;
    levels = g.levels;
  }
  out.sets.resize(levels.size());
  for (std::size_t l = 0; l < levels.size(); ++l) out.sets[l].mix = levels[l];
  const char* xname = out.creep ? "time" : "frequency";
  const char* yname = out.creep ? "creep stiffness" : "|E*|";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t row = rows[r];
    mastercurve::Point p;
    p.temperature_C = t.columns[T_col].value(row);
    p.x = t.columns[*x_col].value(row);
    p.modulus = t.columns[*y_col].value(row);
    if (!std::isfinite(p.temperature_C))
      throw InputError(fmt::format("{}: temperature must be a finite number", t.where(row, T_col)));
    if (!(p.temperature_C > mastercurve::absolute_zero_C))
      throw InputError(fmt::format("{}: temperature {:g} °C is at or below absolute zero (-273.15 °C)", t.where(row, T_col),
                                   p.temperature_C));
    if (!(p.x > 0.0) || !std::isfinite(p.x))
      throw InputError(fmt::format("{}: {} must be positive, not {}", t.where(row, *x_col), xname, t.columns[*x_col].text(row)));
    if (!(p.modulus > 0.0) || !std::isfinite(p.modulus))
      throw InputError(fmt::format("{}: {} must be positive, not {}", t.where(row, *y_col), yname, t.columns[*y_col].text(row)));
    out.sets[code[r]].points.push_back(p);
    out.sets[code[r]].lines.push_back(t.line[row]);
  }
  return out;
}

}  // namespace mix::io
