#include "cli_common.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string_view>
#include <utility>

#include "mix/dem/gyratory.hpp"
#include "mix/error.hpp"
#include "mix/io/output.hpp"

namespace mixtool {

void add_csv_options(CLI::App* cmd, InputOptions& in) {
  cmd->add_option("--delimiter", in.delimiter, "Field delimiter: ',', ';' or 'tab' (default: detected)");
  cmd->add_option("--decimal", in.decimal,
                  "Decimal separator: '.' or ',' (default: '.', or detected when fields are separated by ';')");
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
  cmd->add_flag("--csv-comments", out.csv_comments,
                "CSV: a '# title' line above each table (off: spreadsheets import it as data)");
  cmd->add_option("--csv-layout", out.csv_layout,
                  "CSV with several tables: 'tables' (separated by a blank line; -o DIR/ writes one file per "
                  "table) or 'long' (one table, a leading 'table' column; tables must share a header)")
      ->check(CLI::IsMember({"tables", "long"}))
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
  if (in.decimal.empty()) {
    o.detect_decimal = true;
    return o;
  }
  if (in.decimal.size() != 1 || (in.decimal[0] != '.' && in.decimal[0] != ','))
    throw mix::InputError(fmt::format("--decimal must be '.' or ',', not '{}'", in.decimal));
  o.decimal = in.decimal[0];
  return o;
}

mix::io::Table load_table(const std::string& path, const InputOptions& in) {
  mix::io::Table t = mix::io::read_csv_file(path, csv_options(in));
  for (const auto& note : t.notes) std::cerr << "mixtool: " << mix::io::printable(note) << '\n';
  return t;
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

namespace {
// -o DIR/: a path ending in '/' or naming an existing directory.
bool names_directory(const std::string& output) {
  std::error_code ec;
  return !output.empty() && output != "-" && (output.back() == '/' || std::filesystem::is_directory(output, ec));
}
}  // namespace

void emit(const mix::io::Document& doc, const OutputOptions& out) {
  const auto format = mix::io::parse_format(out.format);
  mix::io::RenderOptions options;
  options.csv_comments = out.csv_comments;
  const bool long_layout = out.csv_layout == "long";
  if (long_layout && format != mix::io::Format::csv)
    throw mix::InputError(fmt::format("--csv-layout long is for --format csv, not --format {}", out.format));
  if (long_layout) {
    try {
      (void)mix::io::long_table(doc);
    } catch (const mix::InputError& e) {
      throw mix::InputError(fmt::format("--csv-layout long: {}; write one file per table with -o DIR/ instead",
                                        e.what()));
    }
    options.csv_long = true;
  }
  if (names_directory(out.output)) {
    if (format != mix::io::Format::csv)
      throw mix::InputError(fmt::format("-o {}: a directory takes one CSV file per table (--format csv); "
                                        "--format {} writes one file, so give a file name",
                                        mix::io::printable(out.output), out.format));
    if (long_layout)
      throw mix::InputError(fmt::format("-o {}: --csv-layout long writes one table, so give a file name, not a "
                                        "directory", mix::io::printable(out.output)));
    const auto files = mix::io::write_csv_tables(out.output, doc, options);
    std::vector<std::string> names;
    for (const auto& f : files) names.push_back(f.filename().string());
    std::cerr << mix::io::printable(fmt::format("mixtool: wrote {} table(s) to {}: {}", files.size(), out.output,
                                                fmt::join(names, ", ")))
              << '\n';
    return;
  }
  if (out.output.empty() || out.output == "-") {
    mix::io::render(doc, format, std::cout, options);
    std::cout.flush();
    if (!std::cout) throw mix::IoError(fmt::format("standard output: cannot write ({})", std::strerror(errno)));
    return;
  }
  mix::io::write_file(out.output, [&](std::ostream& f) { mix::io::render(doc, format, f, options); });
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
// line. A phrase is replaced wherever it occurs, so each is specific to one message form
// (the field name with its struct, and the words around it where the CLI says more). A
// setting (FlagTerms::settings, the DEM commands) is a bare field name of MixDesign,
// GyratorySettings or CalibrationSettings, replaced only as a whole word followed by its
// value, "(now ...)", "=", ">" or "<" (so prose such as "different gyrations" stays).
struct FieldFlag {
  std::string_view field, flag;
  FlagTerms terms = FlagTerms::phrases;
};
constexpr auto kSetting = FlagTerms::settings;
constexpr FieldFlag field_flags[] = {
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
    // mix::io::complete_rows (drop_missing of CsvOptions users, OneWayRequest, mastercurve_points_from_table)
    {"; set drop_missing to skip such rows", "; use --drop-missing to skip such rows"},
    // mix::io::RoleRequest (infer_roles; OneWayRequest has the same fields)
    {"name one in RoleRequest::group", "name one with --group"},
    {"RoleRequest::by column '", "--by column '"},
    {"RoleRequest::responses column '", "--value column '"},
    {"not in RoleRequest::by", "not in --by"},
    // mix::io::OneWayRequest
    {"; set OneWayRequest::sd_type to population if", "; --sd-type population if"},
    // mix::io::gradations_from_table
    {": group_column '", ": --group '"},
    // mix::io::figure_formats / write_figure
    {"figure format '", "--figure-format: '"},
    // mix::tasks::StateFile
    {"continue it by passing resume = true,", "continue it with --resume,"},
    // mix::dem::MixDesign, GyratorySettings, CalibrationSettings, ReplicateRequest (dem predict/calibrate)
    {"pb_pct", "--pb", kSetting},
    {"gsb", "--gsb", kSetting},
    {"gb", "--gb", kSetting},
    {"gmm", "--gmm", kSetting},
    {"coarse_cut_mm", "--cut-mm", kSetting},
    {"gyrations", "--gyrations", kSetting},
    {"particles", "--particles", kSetting},
    {"diameter_mm", "--diameter-mm", kSetting},
    {"extrapolation.target_diameter_mm", "--diameter-mm", kSetting},
    {"shape_ratio", "--shape-ratio", kSetting},
    {"viscosity_cP", "--viscosity-cP", kSetting},
    {"lubrication", "--lubrication", kSetting},
    {"fam_scale", "--fam-scale", kSetting},
    {"air_dilation", "--air-dilation", kSetting},
    {"fines_jamming_fraction", "--fines-jamming", kSetting},
    {"fines_packing_ratio", "--fines-packing-ratio", kSetting},
    {"fam_bingham_number", "--fam-bingham", kSetting},
    {"material.friction", "--friction", kSetting},
    {"material.wall_friction", "--wall-friction", kSetting},
    {"tilt_deg", "--angle-deg", kSetting},
    {"rpm", "--rpm", kSetting},
    {"time_compression", "--time-compression", kSetting},
    {"stiffness_reduction", "--stiffness-reduction", kSetting},
    {"dt_fraction", "--dt-fraction", kSetting},
    {"replicates", "--replicates", kSetting},
    {"threads", "--threads", kSetting},
    {"jobs", "--jobs", kSetting},
    {"initial_step", "--initial-step", kSetting},
    {"max_evaluations", "--max-evaluations", kSetting},
    // mix::dem::GyratorySettings moulds in d_max (dem predict / calibrate)
    {"extrapolation.diameters_dmax", "--extrapolate-dmax"},
    {"mould_diameter_dmax", "--mould-dmax"},
};

// A setting's field name as a whole word followed by a value becomes its flag.
std::string with_setting_flags(const std::string& msg) {
  auto ident = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
  std::string out;
  std::size_t i = 0;
  while (i < msg.size()) {
    if (!ident(msg[i]) || (i > 0 && ident(msg[i - 1]))) {
      out += msg[i++];
      continue;
    }
    std::size_t j = i;
    while (j < msg.size() && ident(msg[j])) ++j;
    std::string_view word(msg.data() + i, j - i);
    while (!word.empty() && word.back() == '.') word.remove_suffix(1);  // a full stop is not part of it
    const std::size_t end = i + word.size();
    std::string_view flag;
    for (const auto& e : field_flags)
      if (e.terms == FlagTerms::settings && e.field == word) flag = e.flag;
    const bool valued = end + 1 < msg.size() && msg[end] == ' ' &&
                        (std::isdigit(static_cast<unsigned char>(msg[end + 1])) ||
                         std::string_view("-+(=<>").find(msg[end + 1]) != std::string_view::npos ||
                         msg.compare(end + 1, 3, "nan") == 0 || msg.compare(end + 1, 3, "inf") == 0);
    out += (!flag.empty() && valued) ? std::string(flag) : std::string(word);
    i = end;
  }
  return out;
}

}  // namespace

std::string dt_fraction_help() {
  return fmt::format("Time step as a fraction of the Rayleigh time; 0 = the law's largest stable step ({:g} under fam, "
                     "{:g} under newtonian and none)",
                     mix::dem::kMaxDtFractionFam, mix::dem::kMaxDtFractionOther);
}

std::string with_flags(std::string message, FlagTerms terms) {
  if (terms == FlagTerms::settings) return with_setting_flags(message);
  for (const auto& [field, flag, kind] : field_flags)
    if (kind == FlagTerms::phrases)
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

void fail_after_output(mix::ExitCode code) {
  if (g_exit_code == 0) g_exit_code = static_cast<int>(code);
}

}  // namespace mixtool

namespace mixtool {

namespace {
// Optimal string alignment distance: insertions, deletions, substitutions and
// transpositions of neighbours each cost 1 ("tuky" -> "tukey" is 1).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (!sub->get_name().empty()) names.push_back(sub->get_name());
  return names;
}
}  // namespace

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  bool tie = false;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best = c;
      best_d = d;
      tie = false;
    } else if (d == best_d && c != best) {
      tie = true;
    }
  }
  if (!best.empty() && !tie && best_d <= std::max<std::size_t>(2, word.size() / 3)) return best;
  // A unique prefix ("tuk" -> "tukey").
  std::string prefixed;
  for (const auto& c : candidates)
    if (word.size() >= 2 && c.size() > word.size() && c.compare(0, word.size(), word) == 0) {
      if (!prefixed.empty()) return {};
      prefixed = c;
    }
  return prefixed;
}

std::optional<std::string> unknown_subcommand(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* cur = &app;
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return std::nullopt;  // an option: CLI11 judges it
    const auto names = subcommand_names(*cur);
    if (names.empty()) return std::nullopt;
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : cur->get_subcommands([](const CLI::App*) { return true; }))
      if (sub->check_name(word)) next = sub;
    if (next) {
      cur = next;
      path += " " + next->get_name();
      continue;
    }
    // Only where a command must follow: a command's own positional FILE is not one.
    if (!cur->get_options([](const CLI::Option* o) { return o->get_positional(); }).empty()) return std::nullopt;
    const std::string suggestion = nearest(word, names);
    const std::string where = path.empty() ? "" : " for 'mixtool" + path + "'";
    if (suggestion.empty())
      return fmt::format("unknown command '{}'{} (commands: {}; run 'mixtool{} --help')", word, where,
                         fmt::join(names, ", "), path);
    return fmt::format("unknown command '{}'{}: did you mean '{}'? (run 'mixtool{} --help')", word, where, suggestion,
                       path);
  }
  return std::nullopt;
}

std::optional<std::string> unknown_option(const CLI::App& cmd, int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    std::string word = argv[i];
    if (word == "--") break;
    if (word.size() < 3 || word.compare(0, 2, "--") != 0) continue;
    if (const auto eq = word.find('='); eq != std::string::npos) word.resize(eq);
    bool known = false;
    std::vector<std::string> names;
    for (const CLI::App* a = &cmd; a; a = a->get_parent()) {
      if (a->get_option_no_throw(word)) known = true;
      for (const CLI::Option* o : a->get_options())
        for (const auto& l : o->get_lnames()) names.push_back("--" + l);
    }
    names.push_back("--help");
    if (known || word == "--help" || word == "--version") continue;
    const std::string suggestion = nearest(word, names);
    return fmt::format("unknown option '{}'{}", word,
                       suggestion.empty() ? std::string() : fmt::format(": did you mean '{}'?", suggestion));
  }
  return std::nullopt;
}

}  // namespace mixtool
