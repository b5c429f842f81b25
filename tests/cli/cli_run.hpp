#pragma once
// Runs the built mixtool end to end for CLI tests: arguments, optional stdin,
// captured stdout/stderr and the exit code. MIXTOOL_PATH comes from CMake.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

struct CliResult {
  int code = -1;
  std::string out, err;
};

inline std::string cli_slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs `mixtool args...` with the working directory at the source root; `in_child`
// runs in the child just before mixtool starts (limits, environment, redirections).
inline CliResult run_mixtool(const std::vector<std::string>& args, const std::string& stdin_text = "",
                             const std::function<void()>& in_child = {}) {
  char out_name[] = "/tmp/mixtool_out_XXXXXX";
  char err_name[] = "/tmp/mixtool_err_XXXXXX";
  char in_name[] = "/tmp/mixtool_in_XXXXXX";
  int out_fd = mkstemp(out_name), err_fd = mkstemp(err_name), in_fd = mkstemp(in_name);
  if (write(in_fd, stdin_text.data(), stdin_text.size()) < 0) {}
  lseek(in_fd, 0, SEEK_SET);
  CliResult r;
  pid_t pid = fork();
  if (pid == 0) {
    dup2(in_fd, 0);
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    if (chdir(MIX_SOURCE_DIR) != 0) _exit(126);
    if (in_child) in_child();
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(MIXTOOL_PATH));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(MIXTOOL_PATH, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  close(out_fd);
  close(err_fd);
  close(in_fd);
  r.out = cli_slurp(out_name);
  r.err = cli_slurp(err_name);
  std::remove(out_name);
  std::remove(err_name);
  std::remove(in_name);
  return r;
}

// Writes text to a fresh temporary file and returns its path.
inline std::string cli_temp_file(const std::string& text, const std::string& suffix = ".csv") {
  static int counter = 0;
  std::string path = "/tmp/mixtool_test_" + std::to_string(getpid()) + "_" + std::to_string(counter++) + suffix;
  std::ofstream(path) << text;
  return path;
}

// Runs `mixtool COMMAND FILE extra...` with `csv` in a temporary FILE, which the command
// must reject as bad input: exit code 2 and a message starting "mixtool: error: FILE".
// Returns the message after FILE (":line:field (column ...): ...").
inline std::string cli_input_error(const std::string& command, const std::string& csv,
                                   const std::vector<std::string>& extra = {}) {
  const auto path = cli_temp_file(csv);
  std::vector<std::string> args{command, path};
  args.insert(args.end(), extra.begin(), extra.end());
  auto r = run_mixtool(args);
  CHECK(r.code == 2);
  const std::string prefix = "mixtool: error: " + path;
  CHECK(r.err.rfind(prefix, 0) == 0);
  return r.err.substr(std::min(r.err.size(), prefix.size()));
}

// Starts argv[0] (looked up on the PATH) in the source directory with stdout and stderr to
// the files `out` and `err`, and returns its pid, for a test that waits for it or kills it.
// OpenMPI's mpirun refuses root without the two variables (the CI container runs as root).
inline pid_t cli_spawn(const std::vector<std::string>& argv, const std::string& out, const std::string& err) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(MIX_SOURCE_DIR) != 0) _exit(126);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    std::vector<char*> v;
    for (const auto& s : argv) v.push_back(const_cast<char*>(s.c_str()));
    v.push_back(nullptr);
    execvp(v[0], v.data());
    _exit(127);
  }
  return pid;
}

// `mixtool args...` as an argv for cli_spawn.
inline std::vector<std::string> mixtool_argv(std::vector<std::string> args) {
  args.insert(args.begin(), MIXTOOL_PATH);
  return args;
}
