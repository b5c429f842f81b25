#pragma once
// Reads a NIST StRD ANOVA .dat file: certified values from the header, data
// through libmix's CSV reader (so the exact centring of the parser is exercised).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include "mix/io/csv.hpp"

struct NistAnova {
  std::string name;
  double df_between = 0, ss_between = 0, ms_between = 0, f = 0;
  double df_within = 0, ss_within = 0, ms_within = 0;
  double r_squared = 0, resid_sd = 0;
  mix::io::Table data;
  std::vector<std::string> group_text, value_text;  // the data as written, for exact references
};

inline NistAnova read_nist_anova(const std::string& path, const std::string& name) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": NIST reference file not found (tests/data/nist/ ships them; see its README.md)");
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(f, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  NistAnova n;
  n.name = name;
  std::regex between(R"(^Between \w+\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+))");
  std::regex within(R"(^Within \w+\s+(\S+)\s+(\S+)\s+(\S+))");
  std::regex r2(R"(Certified R-Squared\s+(\S+))");
  std::regex sd(R"(Standard Deviation\s+(\S+))");
  std::regex range(R"(Data\s+\(lines (\d+) to (\d+)\))");
  std::size_t data_start = 0, data_end = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::smatch m;
    if (std::regex_search(lines[i], m, between)) {
      n.df_between = std::stod(m[1]);
      n.ss_between = std::stod(m[2]);
      n.ms_between = std::stod(m[3]);
      n.f = std::stod(m[4]);
    } else if (std::regex_search(lines[i], m, within)) {
      n.df_within = std::stod(m[1]);
      n.ss_within = std::stod(m[2]);
      n.ms_within = std::stod(m[3]);
    } else if (std::regex_search(lines[i], m, r2)) {
      n.r_squared = std::stod(m[1]);
    } else if (std::regex_search(lines[i], m, sd)) {
      n.resid_sd = std::stod(m[1]);
    } else if (std::regex_search(lines[i], m, range) && data_end == 0) {
      data_start = std::stoul(m[1]) - 1;
      data_end = std::stoul(m[2]);
    }
  }
  std::ostringstream csv;
  csv << "group,response\n";
  for (std::size_t i = data_start; i < std::min(data_end, lines.size()); ++i) {
    std::istringstream ss(lines[i]);
    std::string g, y;
    if (ss >> g >> y) {
      csv << g << ',' << y << '\n';
      n.group_text.push_back(g);
      n.value_text.push_back(y);
    }
  }
  n.data = mix::io::read_csv(csv.str(), path);
  return n;
}

// Log relative error, capped at 15 (exact agreement).
inline double lre(double value, double certified) {
  if (value == certified) return 15.0;
  double e = certified == 0 ? std::fabs(value) : std::fabs(value - certified) / std::fabs(certified);
  return std::min(15.0, -std::log10(e));
}
