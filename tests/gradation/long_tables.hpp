#pragma once
// What the gradation tests share: the shipped datasets and the gradations of a long
// table (sieve_mm, percent_passing), read directly rather than through the library's
// mix::io::gradations_from_table.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mix/gradation.hpp"
#include "mix/io/csv.hpp"

inline mix::io::Table dataset(const std::string& name) {
  return mix::io::read_csv_file(std::string(MIX_SOURCE_DIR) + "/datasets/" + name);
}

// Gradations of a long table grouped by `group` (empty: one gradation named "all").
inline std::map<std::string, mix::gradation::Gradation> gradations(const mix::io::Table& t, const std::string& group) {
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> parts;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string key = group.empty() ? std::string("all") : t.column(group).text(r);
    parts[key].first.push_back(t.column("sieve_mm").value(r));
    parts[key].second.push_back(t.column("percent_passing").value(r));
  }
  std::map<std::string, mix::gradation::Gradation> out;
  for (auto& [k, v] : parts) out.emplace(k, mix::gradation::make_gradation(k, v.first, v.second));
  return out;
}
