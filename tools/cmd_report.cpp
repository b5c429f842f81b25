// mixtool report: the studies of a project file (mixtool.toml) written as one report;
// `mixtool report DIR` reads DIR/mixtool.toml (datasets/ is the UMN reproduction).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "cli_common.hpp"
#include "mix/error.hpp"
#include "mix/io/output.hpp"
#include "mix/report/project.hpp"
#include "mix/report/report.hpp"
#include "version.hpp"

namespace mixtool {
namespace {

struct ReportCliOptions {
  std::string datasets = "datasets";  // a project file or a folder holding mixtool.toml
  std::string out;                    // "" = the project's [report] output, else DIR/report
  std::string only;
  std::string format;  // "", "md", "html" or "md,html"
  bool no_png = false;
  bool pdf = false, xlsx = false;
  std::string paper = "a4";
};

void run(const ReportCliOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(o.datasets, ec))
    throw mix::IoError(fmt::format("{}: no such project file or folder", o.datasets));
  if (!fs::is_directory(o.datasets, ec) && fs::path(o.datasets).extension() != ".toml")
    throw mix::IoError(fmt::format("{}: not a project file (.toml) or a folder holding mixtool.toml", o.datasets));
  const auto project = mix::report::read_project(o.datasets);
  mix::report::ReportOptions opt;
  opt.project = project.file;
  opt.datasets = project.dir;
  opt.out = !o.out.empty() ? fs::path(o.out) : project.output ? *project.output : project.dir / "report";
  opt.only = split_list(o.only);
  opt.png = !o.no_png;
  opt.generator = mixtool::version_text;
  if (o.paper != "a4" && o.paper != "letter")
    throw mix::InputError(fmt::format("--paper takes a4 or letter, not '{}'", o.paper));
  opt.paper = o.paper;
  if (!o.format.empty()) {
    opt.html = opt.markdown = false;
    for (const auto& f : split_list(o.format)) {
      if (f == "md" || f == "markdown") opt.markdown = true;
      else if (f == "html") opt.html = true;
      else throw mix::InputError(fmt::format("--format for report takes md and/or html, not '{}'", f));
    }
  }
  if (o.pdf && !opt.html) throw mix::InputError("--pdf prints the HTML report: add html to --format");
  const bool tty = stderr_is_tty();
  auto progress = [tty](const std::string& what) {
    if (tty) std::cerr << "\r\033[K[mixtool report] " << what << std::flush;
  };
  auto report = mix::report::build_report(opt, progress);
  if (tty) std::cerr << "\r\033[K";
  std::size_t failed = 0;
  const mix::report::Section* write_failed = nullptr;
  for (const auto& s : report.sections) {
    std::cout << fmt::format("{:<14} {}\n", s.id, s.failed ? "FAILED: " + mix::io::printable(s.error) : "ok");
    failed += s.failed;
    if (s.write_failed && !write_failed) write_failed = &s;
  }
  std::cout << fmt::format("wrote {} files under {}/ ({}{}{})\n", report.files.size(), opt.out.string(),
                           opt.html ? "index.html" : "", opt.html && opt.markdown ? ", " : "",
                           opt.markdown ? "report.md" : "");
  // After the report, so that a missing Chromium or libxlsxwriter costs that file only.
  std::string extra_failed;
  if (o.pdf) {
    const auto path = std::filesystem::path(o.out) / "report.pdf";
    if (mix::report::print_pdf(std::filesystem::path(o.out) / "index.html", path, extra_failed))
      std::cout << fmt::format("wrote {}\n", path.string());
  }
  if (o.xlsx) {
    const auto path = std::filesystem::path(o.out) / "report.xlsx";
    try {
      mix::report::write_xlsx(report, path);
      std::cout << fmt::format("wrote {}\n", path.string());
    } catch (const mix::Error& e) {
      if (!extra_failed.empty()) std::cerr << "mixtool: " << mix::io::printable(extra_failed) << "\n";
      extra_failed = e.what();
    }
  }
  if (report.figures_skipped)
    std::cerr << fmt::format("mixtool: note: gnuplot not found on PATH: {} figures skipped (install the Debian "
                             "package gnuplot-nox to draw them)\n",
                             report.figures_skipped);
  if (!extra_failed.empty() && (write_failed || failed))
    std::cerr << "mixtool: " << mix::io::printable(extra_failed) << "\n";
  // A file that could not be written is an I/O error (exit 4) naming it.
  if (write_failed)
    throw mix::IoError(fmt::format("{} of {} report sections failed; {}: {}", failed, report.sections.size(),
                                   write_failed->id, write_failed->error));
  if (failed)
    throw mix::Error(fmt::format("{} of {} report sections failed (marked in the report)", failed,
                                 report.sections.size()),
                     mix::ExitCode::failure);
  if (!extra_failed.empty()) throw mix::Error(extra_failed, mix::ExitCode::failure);
}

}  // namespace

void register_report(CLI::App& app) {
  auto* cmd = app.add_subcommand("report",
                                 "Write the report of a project file (PROJECT.toml, or DIR/mixtool.toml): HTML, Markdown, "
                                 "every table as CSV, every figure as SVG + PNG");
  auto o = std::make_shared<ReportCliOptions>();
  cmd->add_option("project", o->datasets, "Project file, or a folder holding mixtool.toml (datasets: the UMN reproduction)")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->out, "Output directory (default: the project's [report] output, else DIR/report)");
  cmd->add_option("--only", o->only, "Studies to build, comma-separated ids (UMN: statistics, mix-design, compaction, mastercurves, dem)");
  cmd->add_option("--format", o->format, "Outputs: md, html or md,html (default both)");
  cmd->add_flag("--no-png", o->no_png, "SVG figures only (faster)");
  cmd->add_flag("--pdf", o->pdf, "Also print index.html to report.pdf with headless Chromium (when installed)");
  cmd->add_flag("--xlsx", o->xlsx, "Also write every table as a sheet of report.xlsx (libxlsxwriter)");
  cmd->add_option("--paper", o->paper, "Page size of the print stylesheet and the PDF: a4 or letter")->capture_default_str();
  cmd->callback([o] { run_guarded([&] { run(*o); }); });
}

}  // namespace mixtool
