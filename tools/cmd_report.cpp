// mixtool report: the whole analysis regenerated from datasets/ into reports/.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "cli_common.hpp"
#include "mix/error.hpp"
#include "mix/io/output.hpp"
#include "mix/report/report.hpp"

namespace mixtool {
namespace {

struct ReportCliOptions {
  std::string datasets = "datasets";
  std::string out = "reports";
  std::string only;
  std::string format;  // "", "md", "html" or "md,html"
  bool no_png = false;
};

void run(const ReportCliOptions& o) {
  if (!std::filesystem::is_directory(o.datasets))
    throw mix::IoError(fmt::format("{}: not a directory of dataset CSV files", o.datasets));
  mix::report::ReportOptions opt;
  opt.datasets = o.datasets;
  opt.out = o.out;
  opt.only = split_list(o.only);
  opt.png = !o.no_png;
  if (!o.format.empty()) {
    opt.html = opt.markdown = false;
    for (const auto& f : split_list(o.format)) {
      if (f == "md" || f == "markdown") opt.markdown = true;
      else if (f == "html") opt.html = true;
      else throw mix::InputError(fmt::format("--format for report takes md and/or html, not '{}'", f));
    }
  }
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
  std::cout << fmt::format("wrote {} files under {}/ ({}{}{})\n", report.files.size(), o.out,
                           opt.html ? "index.html" : "", opt.html && opt.markdown ? ", " : "",
                           opt.markdown ? "report.md" : "");
  if (report.figures_skipped)
    std::cerr << fmt::format("mixtool: note: gnuplot not found on PATH: {} figures skipped (install the Debian "
                             "package gnuplot-nox to draw them)\n",
                             report.figures_skipped);
  // A file that could not be written is an I/O error (exit 4) naming it.
  if (write_failed)
    throw mix::IoError(fmt::format("{} of {} report sections failed; {}: {}", failed, report.sections.size(),
                                   write_failed->id, write_failed->error));
  if (failed)
    throw mix::Error(fmt::format("{} of {} report sections failed (marked in the report)", failed,
                                 report.sections.size()),
                     mix::ExitCode::failure);
}

}  // namespace

void register_report(CLI::App& app) {
  auto* cmd = app.add_subcommand("report", "Run every analysis over the shipped datasets into reports/ (HTML + Markdown)");
  auto o = std::make_shared<ReportCliOptions>();
  cmd->add_option("datasets", o->datasets, "Directory of dataset CSV files")->capture_default_str();
  cmd->add_option("-o,--output", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--only", o->only, "Sections to build, comma-separated: statistics, mix-design, compaction, mastercurves, dem");
  cmd->add_option("--format", o->format, "Outputs: md, html or md,html (default both)");
  cmd->add_flag("--no-png", o->no_png, "SVG figures only (faster)");
  cmd->callback([o] { run_guarded([&] { run(*o); }); });
}

}  // namespace mixtool
