#pragma once
// What every subcommand shares: reading the input table, the --format/-o output
// options, progress on stderr, and turning exceptions into one line + exit code.
#include <CLI/CLI.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/table.hpp"

namespace mixtool {

struct InputOptions {
  std::string file;             // "-" = stdin
  std::string delimiter;        // "" = detect; ",", ";", "tab"
  std::string decimal;          // "" = '.', or detected with ';' between fields
  bool drop_missing = false;
};

struct OutputOptions {
  std::string format = "text";
  std::string output = "-";     // file, "-" for stdout, or DIR/ (CSV: one file per table)
  bool csv_comments = false;    // --csv-comments: "# title" above each CSV table
  std::string csv_layout = "tables";  // --csv-layout: tables (blank-line separated) | long
};

// Adds the positional FILE (required unless `optional_file`) and the CSV options.
void add_input_options(CLI::App* cmd, InputOptions& in, bool optional_file = false);
// --delimiter/--decimal only (for commands with several named input files).
void add_csv_options(CLI::App* cmd, InputOptions& in);
void add_output_options(CLI::App* cmd, OutputOptions& out);

// A subcommand that reads one table and writes a Document: adds `name` to `app` with
// the positional FILE, the CSV options and --format/-o (its own options follow), and
// runs `body` through run_guarded when the subcommand is chosen.
CLI::App* add_table_command(CLI::App& app, const std::string& name, const std::string& description,
                            InputOptions& in, OutputOptions& out, std::function<void()> body);

mix::io::CsvOptions csv_options(const InputOptions& in);
mix::io::Table load_table(const InputOptions& in);
mix::io::Table load_table(const std::string& path, const InputOptions& in);

// Rows complete in `columns`; with --drop-missing the count dropped goes to stderr.
std::vector<std::size_t> usable_rows(const mix::io::Table& t, const std::vector<std::size_t>& columns,
                                     const InputOptions& in);

// Renders the document to -o (or stdout) in the chosen format. With -o DIR/ (a path
// ending in '/', or an existing directory) and --format csv, each table is its own file
// DIR/<table name>.csv (mix::io::write_csv_tables), listed in a note on stderr.
void emit(const mix::io::Document& doc, const OutputOptions& out);

// Splits "a,b,c" (used by list options).
std::vector<std::string> split_list(const std::string& s);

// True when stderr is a terminal (progress output is shown only then).
bool stderr_is_tty();

// Registered subcommands: each cmd_*.cpp defines one register function.
void register_anova(CLI::App& app);
void register_tukey(CLI::App& app);
void register_pearson(CLI::App& app);
void register_volumetrics(CLI::App& app);
void register_gradation(CLI::App& app);
void register_blend(CLI::App& app);
void register_compaction(CLI::App& app);
void register_mastercurve(CLI::App& app);
void register_dem(CLI::App& app);
void register_report(CLI::App& app);
void register_design(CLI::App& app);
void register_init(CLI::App& app);
void register_fit(CLI::App& app);

// The candidate nearest to `word` (edit distance with transpositions, or a unique
// prefix) when it is close enough to be a likely misspelling; empty otherwise.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates);
// Before parsing: the message for a command word that names no subcommand
// ("unknown command 'tuky' (did you mean 'tukey'?)"), nullopt when there is none.
std::optional<std::string> unknown_subcommand(const CLI::App& app, int argc, const char* const* argv);
// After a parse error: the message for the first --option that `cmd` (or a command
// above it) does not have, with the nearest option it does have.
std::optional<std::string> unknown_option(const CLI::App& cmd, int argc, const char* const* argv);
// Library errors name the field of the request struct ("Options::tref_C"), not a flag:
// `with_flags` rewrites them into the command line's terms through one table
// (cli_common.cpp), which run_guarded applies to every error it prints. The DEM
// commands also rewrite their settings' bare field names (FlagTerms::settings:
// "fam_scale -1: ..." -> "--fam-scale -1: ...") before that.
enum class FlagTerms { phrases, settings };
std::string with_flags(std::string message, FlagTerms terms = FlagTerms::phrases);

// The help of the DEM commands' --dt-fraction (its default, 0, is each law's largest stable step).
std::string dt_fraction_help();

// Wraps a subcommand body: sets the process exit code from mix::Error codes.
void run_guarded(const std::function<void()>& body);
// A command that wrote its output but could not do all of it (an analysis skipped):
// the exit code once the command returns (the first failure's code is kept).
void fail_after_output(mix::ExitCode code);

}  // namespace mixtool
