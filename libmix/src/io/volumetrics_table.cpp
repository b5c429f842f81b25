#include "mix/io/volumetrics_table.hpp"

namespace mix::io {

const std::vector<std::pair<std::string, std::vector<std::string>>>& specimen_column_aliases() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> a = {
      {"gmm", {"gmm"}},
      {"gmb", {"gmb"}},
      {"gb", {"gb"}},
      {"pb_pct", {"pb_pct", "pb", "binder_content_pct", "ac_pct"}},
      {"gsb", {"gsb"}},
      {"gse", {"gse"}},
      {"p0075_pct", {"p0075_pct", "p200_pct", "p200", "passing_0075_pct", "dust_pct"}},
      {"ps_pct", {"ps_pct", "ps"}},
      {"pba_pct", {"pba_pct", "pba"}},
      {"pbe_pct", {"pbe_pct", "pbe"}},
      {"vtm_pct", {"vtm_pct", "va_pct", "air_voids_pct", "vtm", "va"}},
      {"vma_pct", {"vma_pct", "vma"}},
      {"vfa_pct", {"vfa_pct", "vfa"}},
      {"nmas_mm", {"nmas_mm", "nmas"}},
      {"traffic_million_esals", {"traffic_million_esals", "esals_million"}},
  };
  return a;
}

SpecimenColumns specimen_columns(const Table& t) {
  SpecimenColumns index;
  for (const auto& [field, names] : specimen_column_aliases()) {
    bool found = false;
    for (const auto& n : names) {
      for (std::size_t i = 0; i < t.columns.size() && !found; ++i)
        if (iequals(t.columns[i].name, n)) {
          index[field] = i;
          found = true;
        }
      if (found) break;
    }
  }
  return index;
}

std::optional<double> specimen_cell(const Table& t, const SpecimenColumns& columns, const std::string& field,
                                    std::size_t row) {
  auto it = columns.find(field);
  if (it == columns.end()) return std::nullopt;
  const auto& col = t.columns[it->second];
  if (!col.is_numeric() || col.is_missing(row)) return std::nullopt;
  return col.value(row);
}

volumetrics::SpecimenInput specimen_input(const Table& t, const SpecimenColumns& columns, std::size_t row) {
  auto value = [&](const char* field) { return specimen_cell(t, columns, field, row); };
  volumetrics::SpecimenInput in;
  in.gmm = value("gmm");
  in.gmb = value("gmb");
  in.gb = value("gb");
  in.pb_pct = value("pb_pct");
  in.gsb = value("gsb");
  in.gse = value("gse");
  in.p0075_pct = value("p0075_pct");
  in.ps_pct = value("ps_pct");
  in.pba_pct = value("pba_pct");
  in.pbe_pct = value("pbe_pct");
  in.va_pct = value("vtm_pct");
  in.vma_pct = value("vma_pct");
  in.vfa_pct = value("vfa_pct");
  return in;
}

}  // namespace mix::io
