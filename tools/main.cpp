// mixtool: the command line of libmix. Thin: parse, call libmix, print.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "cli_common.hpp"
#include "mix/error.hpp"
#include "mix/io/output.hpp"
#include "version.hpp"

namespace mixtool {
int exit_code();
}

int main(int argc, char** argv) {
  // OpenMP threads of the DEM wait passively at barriers (no spinning: a busy core would
  // otherwise stall the team) unless the user chose a policy. libgomp reads the policy
  // at start-up, so it is set and the program restarted once (docs/dem/model.md).
  if (argc > 1 && (std::strcmp(argv[1], "dem") == 0 || std::strcmp(argv[1], "report") == 0 ||
                   std::strcmp(argv[1], "design") == 0) &&
      !std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT")) {
    setenv("OMP_WAIT_POLICY", "passive", 1);
    execv("/proc/self/exe", argv);  // on failure: carry on with the default policy
  }
  CLI::App app{"mixtool: asphalt mixture laboratory analysis (volumetrics, compaction, statistics, master curves, DEM)"};
  app.set_version_flag("--version", mixtool::version_text);
  app.require_subcommand(1);
  app.fallthrough();
  using namespace mixtool;
  // subcommands (one file each: cmd_*.cpp)
  register_volumetrics(app);
  register_gradation(app);
  register_blend(app);
  register_anova(app);
  register_tukey(app);
  register_pearson(app);
  register_compaction(app);
  register_mastercurve(app);
  register_dem(app);
  register_report(app);
  register_design(app);
  register_init(app);
  app.name("mixtool");  // "Usage: mixtool ...", not the path it was run by
  // A misspelt command is named with the nearest one ("tuky": did you mean 'tukey'?)
  // before CLI11 reads it as a stray argument ("A subcommand is required").
  if (auto unknown = unknown_subcommand(app, argc, argv)) {
    std::cerr << "mixtool: error: " << mix::io::printable(*unknown) << '\n';
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, as every other error (docs/conventions.md).
    std::string message = e.what();
    std::replace(message.begin(), message.end(), '\n', ' ');
    while (!message.empty() && message.back() == ' ') message.pop_back();
    // The deepest command chosen ("mixtool dem predict --help").
    std::string path;
    const CLI::App* chosen = &app;
    for (;;) {
      const auto subs = chosen->get_subcommands();
      if (subs.empty()) break;
      chosen = subs.front();
      path += " " + chosen->get_name();
    }
    if (auto unknown = unknown_option(*chosen, argc, argv)) message = *unknown;
    const std::string help = path.empty() ? "run 'mixtool --help' or 'mixtool COMMAND --help'"
                                          : "run 'mixtool" + path + " --help'";
    std::cerr << "mixtool: error: " << mix::io::printable(message) << " (" << help << ")\n";
    return 2;
  }
  // Output lost on its way to standard output (> /dev/full) is an error too.
  int code = exit_code();
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    const int err = errno;
    if (code == 0) {
      std::cerr << "mixtool: error: standard output: cannot write (" << std::strerror(err) << ")\n";
      code = static_cast<int>(mix::ExitCode::io);
    }
  }
  return code;
}
