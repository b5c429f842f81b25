// --pdf: the report's HTML printed by headless Chromium. Chromium is started with
// posix_spawn and an argument vector (no shell, so no path is ever interpreted), a
// private profile in a temporary directory, and a time limit; the PDF is written to
// a temporary beside the target and renamed, so it is whole or absent.
#include <fmt/format.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <string_view>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "mix/report/report.hpp"

extern char** environ;

namespace mix::report {

namespace fs = std::filesystem;

fs::path find_chromium() {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::vector<std::string> dirs;
  for (std::string d; std::getline(ss, d, ':');)
    if (!d.empty()) dirs.push_back(d);
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
    for (const auto& d : dirs) {
      const fs::path p = fs::path(d) / name;
      if (access(p.c_str(), X_OK) == 0) return p;
    }
  return {};
}

namespace {

std::string last_line(const fs::path& log) {
  std::ifstream f(log);
  std::string line, last;
  while (std::getline(f, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

// file:// URL of an absolute path, percent-encoded (a '#', '?', '%' or space in a
// directory name is part of the path, not URL syntax).
std::string file_url(const fs::path& p) {
  std::string out = "file://";
  for (unsigned char c : p.string()) {
    if (std::isalnum(c) || std::string_view("/-._~").find(static_cast<char>(c)) != std::string_view::npos)
      out += static_cast<char>(c);
    else
      out += fmt::format("%{:02X}", c);
  }
  return out;
}

}  // namespace

bool print_pdf(const fs::path& html, const fs::path& pdf, std::string& message) {
  const fs::path browser = find_chromium();
  if (browser.empty()) {
    message = "no PDF: Chromium is not installed (Debian package chromium); open index.html and print it instead";
    return false;
  }
  std::error_code ec;
  const fs::path abs_html = fs::absolute(html, ec);
  const fs::path target = fs::absolute(pdf, ec);
  char tmpl[] = "/tmp/mixtool-pdf-XXXXXX";
  if (!mkdtemp(tmpl)) {
    message = "no PDF: cannot create a temporary directory for Chromium's profile";
    return false;
  }
  const fs::path work(tmpl);
  const fs::path partial = target.parent_path() / fmt::format(".{}.partial", target.filename().string());
  const fs::path log = work / "chromium.log";
  std::vector<std::string> args = {browser.string(),
                                   "--headless",
                                   "--disable-gpu",
                                   "--no-first-run",
                                   "--no-default-browser-check",
                                   "--disable-background-networking",
                                   "--disable-component-update",
                                   "--disable-sync",
                                   "--disable-extensions",
                                   "--no-pdf-header-footer",
                                   "--user-data-dir=" + (work / "profile").string(),
                                   "--print-to-pdf=" + partial.string(),
                                   file_url(abs_html)};
  if (geteuid() == 0) args.insert(args.begin() + 1, "--no-sandbox");  // Chromium refuses root without it
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  bool ok = false;
  if (rc != 0) {
    message = fmt::format("no PDF: cannot start {}", browser.string());
  } else {
    // Chromium prints a 100-page report in seconds; 5 minutes means it hangs.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    int status = 0;
    pid_t done = 0;
    while ((done = waitpid(pid, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (done == 0) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      message = fmt::format("no PDF: {} did not finish within 5 minutes", browser.string());
    } else if (done < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::exists(partial, ec) ||
               fs::file_size(partial, ec) == 0) {
      const std::string why = last_line(log);
      message = fmt::format("no PDF: {} failed{}{}", browser.string(), why.empty() ? "" : ": ", why);
    } else {
      fs::rename(partial, target, ec);
      if (ec) message = fmt::format("no PDF: cannot write {}: {}", target.string(), ec.message());
      ok = !ec;
    }
  }
  fs::remove(partial, ec);
  fs::remove_all(work, ec);
  return ok;
}

}  // namespace mix::report
