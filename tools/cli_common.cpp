#include "cli_common.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string_view>
#include <utility>

#include "mix/error.hpp"
#include "mix/io/output.hpp"

namespace mixtool {

void add_csv_options(CLI::App* cmd, InputOptions& in) {
  cmd->add_option("--delimiter", in.delimiter, "Field delimiter: ',', ';' or 'tab' (default: detected)");
  cmd->add_option("--decimal", in.decimal, "Decimal separator: '.' or ','")->capture_default_str();
  cmd->add_flag("--drop-missing", in.drop_missing,
                "Skip rows with empty/NA cells in the columns used (count reported on stderr)");
}

void add_input_options(CLI::App* cmd, InputOptions& in, bool optional_file) {
  auto* opt = cmd->add_option("file", in.file, "Input CSV file, or - for standard input");
  if (!optional_file) opt->required();
  add_csv_options(cmd, in);
}

void add_output_options(CLI::App* cmd, OutputOptions& out) {
  cmd->add_option("--format", out.format, "Output format: text, csv, json, md or tex")
      ->capture_default_str();
  cmd->add_option("-o,--output", out.output, "Write the output to this file (- = stdout)")
      ->capture_default_str();
}

CLI::App* add_table_command(CLI::App& app, const std::string& name, const std::string& description,
                            InputOptions& in, OutputOptions& out, std::function<void()> body) {
  auto* cmd = app.add_subcommand(name, description);
  add_input_options(cmd, in);
  add_output_options(cmd, out);
  cmd->callback([body = std::move(body)] { run_guarded(body); });
  return cmd;
}

mix::io::CsvOptions csv_options(const InputOptions& in) {
  mix::io::CsvOptions o;
  if (in.delimiter.empty()) o.delimiter = 0;
  else if (in.delimiter == "tab" || in.delimiter == "\\t" || in.delimiter == "\t") o.delimiter = '\t';
  else if (in.delimiter.size() == 1) o.delimiter = in.delimiter[0];
  else throw mix::InputError(fmt::format("--delimiter must be one character or 'tab', not '{}'", in.delimiter));
  if (in.decimal.size() != 1 || (in.decimal[0] != '.' && in.decimal[0] != ','))
    throw mix::InputError(fmt::format("--decimal must be '.' or ',', not '{}'", in.decimal));
  o.decimal = in.decimal[0];
  return o;
}

mix::io::Table load_table(const std::string& path, const InputOptions& in) {
  return mix::io::read_csv_file(path, csv_options(in));
}

mix::io::Table load_table(const InputOptions& in) { return load_table(in.file, in); }

std::vector<std::size_t> usable_rows(const mix::io::Table& t, const std::vector<std::size_t>& columns,
                                     const InputOptions& in) {
  std::size_t dropped = 0;
  auto rows = mix::io::complete_rows(t, columns, in.drop_missing, &dropped);
  if (dropped) std::cerr << fmt::format("mixtool: {}: dropped {} row(s) with missing values\n", t.source, dropped);
  if (rows.empty()) throw mix::InputError(fmt::format("{}: no complete rows left to analyse", t.source));
  return rows;
}

void emit(const mix::io::Document& doc, const OutputOptions& out) {
  const auto format = mix::io::parse_format(out.format);
  if (out.output.empty() || out.output == "-") {
    mix::io::render(doc, format, std::cout);
    std::cout.flush();
    if (!std::cout) throw mix::IoError(fmt::format("standard output: cannot write ({})", std::strerror(errno)));
    return;
  }
  mix::io::write_file(out.output, [&](std::ostream& f) { mix::io::render(doc, format, f); });
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    auto b = item.find_first_not_of(' '), e = item.find_last_not_of(' ');
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

bool stderr_is_tty() { return isatty(STDERR_FILENO) == 1; }

namespace {
int g_exit_code = 0;
}

// Every error is one line: a label quoted into the message keeps its line breaks and
// other control characters as \n, \xHH (mix::printable).
namespace {

// Request-struct field (as a library message names it) -> what sets it on the command
// line. A fragment is replaced wherever it occurs, so each is specific to one message
// form (the field name with its struct, and the words around it where the CLI says more).
constexpr std::pair<std::string_view, std::string_view> field_flags[] = {
    // mix::compaction::Specimen
    {"(Specimen::gmm)", "(use --gmm or a 'gmm' column)"},
    {"(Specimen::mass_g)", "(--mass-g or a 'mass_g' column)"},
    {"(Specimen::gmb_final)", "(--gmb-final)"},
    // mix::gradation::SummaryOptions
    {"SummaryOptions::nmps_mm: ", "--nmps: "},
    {"SummaryOptions::pbe_pct needs SummaryOptions::gb", "--pbe needs --gb"},
    // mix::mastercurve::Options and the saved-fit file
    {"Options::shift ", "--shift "},
    {"a reference temperature (Options::tref_C)", "--tref"},
    {"another reference temperature (Options::tref_C)", "another --tref"},
    {"(write the file with mix::mastercurve::save)", "(write the file with mixtool mastercurve --save)"},
};

}  // namespace

std::string with_flags(std::string message) {
  for (const auto& [field, flag] : field_flags)
    for (auto at = message.find(field); at != std::string::npos; at = message.find(field, at + flag.size()))
      message.replace(at, field.size(), flag);
  return message;
}

void run_guarded(const std::function<void()>& body) {
  try {
    body();
  } catch (const mix::Error& e) {
    std::cerr << "mixtool: error: " << mix::io::printable(with_flags(e.what())) << '\n';
    g_exit_code = static_cast<int>(e.code());
  } catch (const std::filesystem::filesystem_error& e) {
    // e.g. --vtk or -o under a path that is a file: an I/O problem, named by its path
    std::cerr << "mixtool: error: " << mix::io::printable(e.path1().string() + ": " + e.code().message()) << '\n';
    g_exit_code = static_cast<int>(mix::ExitCode::io);
  } catch (const std::bad_alloc&) {
    std::cerr << "mixtool: error: out of memory\n";
    g_exit_code = 1;
  } catch (const std::exception& e) {
    std::cerr << "mixtool: error: " << mix::io::printable(e.what()) << '\n';
    g_exit_code = 1;
  }
}

int exit_code() { return g_exit_code; }

}  // namespace mixtool
