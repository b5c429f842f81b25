// `mixtool init DIR`: a project file proposed from the columns of DIR's CSV files.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <sstream>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/roles.hpp"
#include "mix/mastercurve.hpp"
#include "mix/report/project.hpp"

namespace mix::report {

namespace fs = std::filesystem;

namespace {

// A TOML basic string.
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += static_cast<char>(c);
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\u{:04x}", c);
    else out += static_cast<char>(c);
  }
  return out + "\"";
}

std::string toml_list(const std::vector<std::string>& v) {
  std::vector<std::string> q;
  for (const auto& s : v) q.push_back(toml_string(s));
  return fmt::format("[{}]", fmt::join(q, ", "));
}

// A study id from a file stem (and a suffix): letters, digits, '-', '_'.
std::string make_id(const std::string& stem, std::vector<std::string>& used) {
  std::string id;
  for (char c : stem) id += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  if (id.empty()) id = "study";
  if (id.size() > 60) id.resize(60);
  std::string unique = id;
  for (int k = 2; std::find(used.begin(), used.end(), unique) != used.end(); ++k) unique = fmt::format("{}_{}", id, k);
  used.push_back(unique);
  return unique;
}

bool has_any(const io::Table& t, std::initializer_list<const char*> names) {
  return std::any_of(names.begin(), names.end(), [&](const char* n) { return t.find(n).has_value(); });
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

struct Proposal {
  std::string kind;
  std::vector<std::string> lines;  // key = value   # comment
};

std::string line(const std::string& key, const std::string& value, const std::string& comment = {}) {
  std::string l = key + " = " + value;
  if (!comment.empty()) l += std::string(l.size() < 40 ? 40 - l.size() : 1, ' ') + "# " + comment;
  return l;
}

std::vector<Proposal> propose(const io::Table& t) {
  std::vector<Proposal> out;
  if (has_any(t, {"N", "gyration", "gyrations", "gyration_number"}) && has_any(t, {"height_mm", "height", "percent_gmm"})) {
    out.push_back({"compaction",
                   {line("criteria", "\"aashto\"", "guessed: AASHTO R 35 gyration levels"),
                    "# traffic_million_esals = 10            # set: selects Ninitial/Ndesign/Nmax",
                    line("locking_rule", "\"pine\"", "report Section 2.3 (2-2-3 rule)")}});
    return out;
  }
  if (has_any(t, {"temperature_C"}) && has_any(t, {"frequency_Hz", "time_s"}) &&
      has_any(t, {"estar_GPa", "estar_MPa", "stiffness_GPa", "stiffness_MPa"})) {
    const bool creep = has_any(t, {"time_s"});
    out.push_back({"mastercurve",
                   {line("model", creep ? "\"power\"" : "\"sigmoid\"", "guessed from the columns"),
                    line("shift", "\"polynomial\""), line("tref_C", creep ? "-12.0" : "21.1", "guessed")}});
    return out;
  }
  // Sieve analyses (long or wide, as `mixtool gradation` reads them).
  if (has_any(t, {"sieve_mm", "sieve", "size_mm", "sieve_size_mm"})) {
    out.push_back({"gradation",
                   {"# nmas_mm = 12.5                        # set: the NMAS the M 323 control points are judged at",
                    "# proportions = [...]                   # set: % per stockpile, in the file's order, for a blend"}});
    return out;
  }
  if (has_any(t, {"gmm"}) && has_any(t, {"gmb"})) {
    out.push_back({"volumetrics",
                   {"# nmas_mm = 12.5                        # set: the M 323 criteria need the NMAS",
                    "# traffic_million_esals = 10            # set: and the design traffic (VFA)"}});
    return out;
  }
  // Summary rows: COL_mean with COL_sd or COL_cv(_pct) and an n column.
  const auto n_col = t.find("n");
  std::vector<Proposal> summaries;
  for (const auto& c : t.columns) {
    if (!c.is_numeric() || !ends_with(c.name, "_mean") || !n_col) continue;
    const std::string base = c.name.substr(0, c.name.size() - 5);
    std::string spread_key, spread;
    for (const auto& [key, cand] : std::vector<std::pair<std::string, std::string>>{
             {"sd", base + "_sd"}, {"cv", base + "_cv"}, {"cv", base + "_cv_pct"}})
      if (t.find(cand)) {
        spread_key = key;
        spread = cand;
        break;
      }
    if (spread.empty()) continue;
    io::RoleRequest req;
    req.reserved = {c.name, "n", spread};
    std::vector<std::string> lines;
    try {
      const auto roles = io::infer_roles(t, req);
      lines.push_back(line("group", toml_string(t.columns[roles.group].name), "guessed: the first text column"));
      std::vector<std::string> strata;
      for (auto s : roles.strata) strata.push_back(t.columns[s].name);
      if (!strata.empty()) lines.push_back(line("strata", toml_list(strata), "guessed: one analysis per value"));
    } catch (const Error&) {
      continue;
    }
    lines.push_back(line("mean", toml_string(c.name)));
    lines.push_back(line(spread_key, toml_string(spread)));
    lines.push_back(line("n", "\"n\""));
    lines.push_back(line("sd_type", "\"sample\"", "guessed: say \"population\" if SD or CV divide by n"));
    summaries.push_back({"anova", lines});
  }
  if (!summaries.empty()) return summaries;
  // Raw replicates: the roles `mixtool anova` infers.
  try {
    const auto roles = io::infer_roles(t, {});
    if (roles.responses.empty() || t.columns[roles.group].is_numeric()) return out;
    if (t.columns[roles.group].levels.size() < 2 || t.columns[roles.group].levels.size() == t.rows()) return out;
    std::vector<std::string> responses, strata, labels;
    for (auto r : roles.responses) responses.push_back(t.columns[r].name);
    // A text column with a value per row (specimen labels) is not a stratum.
    for (auto s : roles.strata)
      (!t.columns[s].is_numeric() && t.columns[s].levels.size() == t.rows() ? labels : strata).push_back(t.columns[s].name);
    std::vector<std::string> lines = {
        line("group", toml_string(t.columns[roles.group].name), "guessed: the first text column"),
        line("responses", toml_list(responses), "guessed: the numeric columns"),
        line("strata", toml_list(strata),
             strata.empty() ? (labels.empty() ? "guessed: none" : fmt::format("guessed: none ({} labels the rows)", fmt::join(labels, ", ")))
                            : "guessed: one analysis per value")};
    lines.push_back(line("method", "\"tukey\"", "or \"games-howell\" for unequal variances"));
    out.push_back({"tukey", lines});
    if (responses.size() >= 2) out.push_back({"pearson", {line("columns", toml_list(responses), "guessed")}});
  } catch (const Error&) {
  }
  return out;
}

}  // namespace

std::string propose_project(const fs::path& dir, std::vector<std::string>* proposals) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(fmt::format("{}: not a folder", dir.string()));
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec) && e.path().extension() == ".csv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(fmt::format("{}: no CSV files to propose studies for", dir.string()));
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char date[16];
  std::strftime(date, sizeof date, "%Y-%m-%d", &tm);
  std::ostringstream o;
  o << "# Project file proposed by `mixtool init` for the CSV files of this folder.\n"
       "# Check every line marked \"guessed\" and the commented keys marked \"set\", then run\n"
       "#   mixtool report " << dir.string() << "\n"
       "# Keys and study kinds: docs/project-file.md.\n\n"
       "[report]\n"
    << line("title", "\"Laboratory report\"", "set") << "\n"
    << line("laboratory", "\"\"", "set") << "\n"
    << line("author", "\"\"", "set") << "\n"
    << "date = " << date << "\n";
  std::vector<std::string> used;
  for (const auto& f : files) {
    const std::string name = f.filename().string();
    o << "\n";
    io::Table t;
    try {
      t = io::read_csv_file(f.string());
    } catch (const Error& e) {
      o << "# " << name << ": not proposed, it does not read as CSV: " << e.what() << "\n";
      continue;
    }
    o << "# " << name << ": " << t.rows() << " rows; columns " << fmt::format("{}", fmt::join(t.names(), ", ")) << "\n";
    const auto ps = propose(t);
    if (ps.empty()) {
      o << "# No study proposed: no grouping text column with replicates, and not a compaction, master-curve,\n"
           "# volumetrics or summary-rows table.\n";
      continue;
    }
    for (const auto& p : ps) {
      const std::string id = make_id(f.stem().string() + (ps.size() > 1 && p.kind == "pearson" ? "_correlation" : ""), used);
      o << "[[study]]\n"
        << "id = " << toml_string(id) << "\n"
        << line("kind", toml_string(p.kind), "guessed from the columns") << "\n"
        << "title = " << toml_string(id) << "\n"
        << "data = " << toml_string(name) << "\n";
      for (const auto& l : p.lines) o << l << "\n";
      if (proposals) proposals->push_back(name + ": " + p.kind);
    }
  }
  return o.str();
}

}  // namespace mix::report
