// mixtool init: a commented project file for the CSV files of a folder.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "cli_common.hpp"
#include "mix/error.hpp"
#include "mix/io/output.hpp"
#include "mix/report/project.hpp"

namespace mixtool {
namespace {

struct InitOptions {
  std::string dir;
  bool force = false;
};

void run(const InitOptions& o) {
  namespace fs = std::filesystem;
  const fs::path file = fs::path(o.dir) / "mixtool.toml";
  std::error_code ec;
  if (fs::exists(file, ec) && !o.force)
    throw mix::InputError(fmt::format("{}: already exists (--force replaces it)", file.string()));
  std::vector<std::string> proposals;
  const std::string text = mix::report::propose_project(o.dir, &proposals);
  mix::report::parse_project(text, file);  // what init writes, report reads
  mix::io::write_file(file, text);
  std::cout << fmt::format("wrote {}: {} studies proposed\n", file.string(), proposals.size());
  for (const auto& p : proposals) std::cout << "  " << p << "\n";
  std::cout << fmt::format("check the lines marked \"guessed\" and \"set\", then run: mixtool report {}\n", o.dir);
}

}  // namespace

void register_init(CLI::App& app) {
  auto* cmd = app.add_subcommand("init", "Write DIR/mixtool.toml: a commented project file proposing a study per CSV file");
  auto o = std::make_shared<InitOptions>();
  cmd->add_option("dir", o->dir, "Folder of CSV files")->required();
  cmd->add_flag("--force", o->force, "Replace an existing mixtool.toml");
  cmd->callback([o] { run_guarded([&] { run(*o); }); });
}

}  // namespace mixtool
