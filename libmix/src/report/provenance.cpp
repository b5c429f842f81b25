// The report's provenance: the program, the date, and every input with its SHA-256.
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>

#include "mix/error.hpp"
#include "section.hpp"
#include "sha256.hpp"

namespace mix::report::detail {

namespace fs = std::filesystem;

namespace {
// UTC now, or SOURCE_DATE_EPOCH when set (reproducible builds).
std::string utc_date() {
  std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  if (const char* e = std::getenv("SOURCE_DATE_EPOCH"); e && *e) {
    char* end = nullptr;
    const long long v = std::strtoll(e, &end, 10);
    if (end && *end == '\0' && v >= 0) t = static_cast<std::time_t>(v);
  }
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02} {:02}:{:02} UTC", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour,
                     tm.tm_min);
}

InputFile input(const fs::path& p) {
  InputFile f;
  f.path = p;
  std::error_code ec;
  f.bytes = fs::file_size(p, ec);
  if (ec) throw IoError(fmt::format("{}: cannot read the file's size for the provenance", p.string()));
  f.sha256 = sha256_file(p);
  return f;
}
}  // namespace

Provenance provenance(const ReportOptions& options, const std::vector<fs::path>& inputs) {
  Provenance pv;
  pv.generator = options.generator.empty() ? "libmix" : options.generator;
  pv.date = options.date.empty() ? utc_date() : options.date;
  pv.paper = options.paper;
  for (const auto& p : inputs) pv.inputs.push_back(input(p));
  if (!options.project_file.empty()) {
    pv.inputs.push_back(input(options.project_file));
    std::ifstream f(options.project_file, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    pv.project_name = options.project_file.filename().string();
    pv.project_text = s.str();
  }
  return pv;
}

}  // namespace mix::report::detail
