#pragma once
// `mixtool report`: every analysis of libmix run over the shipped datasets and
// written as one readable report — reports/index.html (self-contained, figures
// inlined) and reports/report.md, with every table as CSV under tables/ and every
// figure as SVG + PNG + the gnuplot script and data that drew it under figures/.
// Every number comes from the library at run time; nothing is pasted.
#include <filesystem>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mix/io/figure.hpp"
#include "mix/io/table.hpp"

namespace mix::report {

struct ReportOptions {
  // The project file (mix/report/project.hpp); empty: the UMN reproduction's
  // sections over `datasets` (what datasets/mixtool.toml declares).
  std::filesystem::path project;
  std::filesystem::path datasets = "datasets";
  std::filesystem::path out = "reports";
  std::vector<std::string> only;        // study ids; empty = all
  bool html = true, markdown = true;
  bool png = true;                      // also render PNG beside every SVG
  // Provenance (docs/report.md): the program that wrote the report ("mixtool 0.9.0
  // (commit abc1234)", from the CLI), the date printed (empty: now, UTC), and the
  // project file shown in an appendix and hashed with the inputs (empty: none).
  std::string generator;
  std::string date;
  std::filesystem::path project_file;
  // Page size of the print stylesheet and of --pdf: "a4" or "letter".
  std::string paper = "a4";
};

struct Block {
  enum class Kind { heading, paragraph, table, figure };
  Kind kind = Kind::paragraph;
  std::string text;                     // heading / paragraph / caption
  io::TextTable table;
  std::string id;                       // file stem of a table CSV or figure
  std::filesystem::path svg, png;       // figures
  std::size_t series = 0;               // plotted series (figures)
};

struct Section {
  std::string id, title, kind;          // the study's id, title and kind
  std::string notes;                    // the study's notes in the project file
  std::vector<std::string> findings;    // one line each, for the summary at the top
  std::vector<Block> blocks;
  bool failed = false;
  std::string error;
  bool write_failed = false;            // the failure was an I/O error (a file that could not be written)
};

// One input of the report: every dataset a section read, and the project file.
struct InputFile {
  std::filesystem::path path;
  std::uintmax_t bytes = 0;
  std::string sha256;                   // lowercase hex, as sha256sum prints it
};

struct Provenance {
  std::string generator, date;          // "mixtool X (commit Y)"; "2026-12-24 03:40 UTC"
  std::string paper = "a4";
  std::vector<InputFile> inputs;        // in the order first read
  std::string project_name;             // the project file's name (empty: no project file)
  std::string project_text;             // its text, printed in an appendix
};

struct Report {
  std::string title = "mixtool report", laboratory, author, date, description;
  std::string project_file;             // the project file read ("" for the built-in UMN project)
  std::vector<Section> sections;
  Provenance provenance;
  std::vector<std::filesystem::path> files;  // everything written
  std::size_t figures_skipped = 0;           // not drawn: gnuplot is not installed
  bool ok() const;
};

using Progress = std::function<void(const std::string&)>;

// Section ids of the UMN reproduction in report order: statistics, mix-design,
// compaction, mastercurves, dem.
std::vector<std::string> section_ids();

// Builds one section per study of the project (a failing study is marked with its
// one-line error and the rest still run) and writes the outputs. Throws for an
// invalid project file or an unknown study in `only` (before creating anything), an
// unusable output directory and an index that cannot be written. Every file is
// written whole or not at all (mix/io/output.hpp); the files a section owns (its
// table and figure name prefixes) that this run did not write are removed, all of
// them when the section failed, so no table of an earlier run is left beside the
// report. Study X owns the files named X_*, the UMN sections their fixed prefixes
// (anova_, correlation_, ...); a file matching several prefixes belongs to the
// longest. Without gnuplot the figures are skipped and counted.
Report build_report(const ReportOptions& options, const Progress& progress = {});

// Writers, exposed for tests (libmix/src/report/html.cpp). Both number the tables
// and figures, open with a table of contents and the provenance, show field names
// as labels ("VMA, %"), give each numeric column one precision and p-values one
// style, and print a missing value as an em dash with a footnote.
std::string render_markdown(const Report& report);
std::string render_html(const Report& report);

// The report's HTML printed to PDF by headless Chromium (print.cpp): true when
// written; false with `message` set to one line saying why not (Chromium not
// installed, or it failed). Chromium runs through posix_spawn with an argument
// vector (no shell), with a private profile directory removed afterwards.
bool print_pdf(const std::filesystem::path& html, const std::filesystem::path& pdf, std::string& message);
// The browser print_pdf uses: chromium, chromium-browser or google-chrome on PATH
// (empty when none is).
std::filesystem::path find_chromium();

// Every table of the report as one sheet of an Excel workbook (xlsx.cpp), numbers
// as numbers, a missing value as an empty cell; sheet names from the table ids
// (31 characters, unique). Throws IoError when the workbook cannot be written and
// when mixtool was built without libxlsxwriter (xlsx_available() is false).
void write_xlsx(const Report& report, const std::filesystem::path& path);
bool xlsx_available();

}  // namespace mix::report
