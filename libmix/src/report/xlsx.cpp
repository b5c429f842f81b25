// --xlsx: every table of the report as one sheet of a workbook (libxlsxwriter), with
// a first sheet listing them. Numbers are written as numbers at full precision, a
// missing value as an empty cell, text as text.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "mix/error.hpp"
#include "mix/report/report.hpp"

#ifdef MIX_HAVE_XLSXWRITER
#include <xlsxwriter.h>
#endif

namespace mix::report {

namespace fs = std::filesystem;

bool xlsx_available() {
#ifdef MIX_HAVE_XLSXWRITER
  return true;
#else
  return false;
#endif
}

#ifdef MIX_HAVE_XLSXWRITER
namespace {

// A sheet name Excel accepts: at most 31 characters, none of []:*?/\, unique
// ignoring case (a repeated name gets "~2", "~3", ...).
std::string sheet_name(const std::string& id, std::set<std::string>& used) {
  std::string base;
  for (char c : id) base += std::string_view("[]:*?/\\'").find(c) == std::string_view::npos ? c : '_';
  if (base.empty()) base = "table";
  auto lower = [](std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  std::string name = base.substr(0, 31);
  for (int k = 2; used.count(lower(name)); ++k) {
    const std::string suffix = fmt::format("~{}", k);
    name = base.substr(0, 31 - suffix.size()) + suffix;
  }
  used.insert(lower(name));
  return name;
}

void check(lxw_error e, const fs::path& path, const char* what) {
  if (e != LXW_NO_ERROR) throw IoError(fmt::format("{}: {}: {}", path.string(), what, lxw_strerror(e)));
}

}  // namespace

void write_xlsx(const Report& report, const fs::path& path) {
  const fs::path partial = path.parent_path() / fmt::format(".{}.partial", path.filename().string());
  lxw_workbook* wb = workbook_new(partial.c_str());
  if (!wb) throw IoError(fmt::format("{}: cannot create the workbook", path.string()));
  lxw_format* bold = workbook_add_format(wb);
  format_set_bold(bold);
  lxw_format* wrap = workbook_add_format(wb);
  format_set_text_wrap(wrap);
  format_set_bold(wrap);
  lxw_worksheet* index = workbook_add_worksheet(wb, "Contents");
  worksheet_write_string(index, 0, 0, "Table", bold);
  worksheet_write_string(index, 0, 1, "Sheet", bold);
  worksheet_write_string(index, 0, 2, "Title", bold);
  worksheet_write_string(index, 0, 3, "CSV", bold);
  worksheet_set_column(index, 1, 1, 32, nullptr);
  worksheet_set_column(index, 2, 2, 90, nullptr);
  std::set<std::string> used = {"contents"};
  int number = 0;
  for (const auto& s : report.sections)
    for (const auto& b : s.blocks) {
      if (b.kind != Block::Kind::table) continue;
      ++number;
      const io::TextTable& t = b.table;
      const std::string name = sheet_name(b.id, used);
      lxw_worksheet* ws = workbook_add_worksheet(wb, name.c_str());
      if (!ws) {
        workbook_close(wb);
        fs::remove(partial);
        throw IoError(fmt::format("{}: cannot add the sheet '{}'", path.string(), name));
      }
      const auto r0 = static_cast<lxw_row_t>(number);
      worksheet_write_number(index, r0, 0, number, nullptr);
      worksheet_write_string(index, r0, 1, name.c_str(), nullptr);
      worksheet_write_string(index, r0, 2, t.title.c_str(), nullptr);
      worksheet_write_string(index, r0, 3, ("tables/" + b.id + ".csv").c_str(), nullptr);
      worksheet_write_string(ws, 0, 0, fmt::format("Table {}. {}", number, t.title).c_str(), bold);
      for (std::size_t c = 0; c < t.header.size(); ++c)
        worksheet_write_string(ws, 1, static_cast<lxw_col_t>(c), t.header[c].c_str(), wrap);
      lxw_row_t r = 2;
      for (const auto& row : t.rows) {
        for (std::size_t c = 0; c < row.size(); ++c) {
          const io::Cell& cell = row[c];
          const auto col = static_cast<lxw_col_t>(c);
          if (cell.is_missing || (cell.number && !std::isfinite(*cell.number))) continue;  // empty cell
          if (cell.number) worksheet_write_number(ws, r, col, *cell.number, nullptr);
          else if (!cell.text.empty()) worksheet_write_string(ws, r, col, cell.text.c_str(), nullptr);
        }
        ++r;
      }
      ++r;
      for (const auto& n : t.notes) worksheet_write_string(ws, r++, 0, n.c_str(), nullptr);
      worksheet_set_column(ws, 0, 0, 28, nullptr);
      if (t.header.size() > 1) worksheet_set_column(ws, 1, static_cast<lxw_col_t>(t.header.size() - 1), 14, nullptr);
      worksheet_freeze_panes(ws, 2, 0);
    }
  const lxw_error e = workbook_close(wb);
  if (e != LXW_NO_ERROR) {
    std::error_code ec;
    fs::remove(partial, ec);
  }
  check(e, path, "cannot write the workbook");
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec) throw IoError(fmt::format("{}: cannot write the workbook: {}", path.string(), ec.message()));
}
#else
void write_xlsx(const Report&, const fs::path& path) {
  throw IoError(fmt::format("{}: this mixtool was built without libxlsxwriter (install the Debian package "
                            "libxlsxwriter-dev and rebuild)",
                            path.string()));
}
#endif

}  // namespace mix::report
