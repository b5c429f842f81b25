// The state file of a resumable run: POSIX append + fsync per finished task, so a kill
// (or an expired allocation) loses at most the task that was running.
#include "mix/tasks/checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mix/error.hpp"

namespace mix::tasks {

std::uint64_t fingerprint(const std::string& canonical_text) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a offset basis
  for (unsigned char c : canonical_text) {
    h ^= c;
    h *= 0x100000001b3ull;  // FNV prime
  }
  return h;
}

namespace {
std::string header(std::uint64_t fp, std::size_t n) { return fmt::format("# mixtool state v1 fingerprint {:016x} tasks {}", fp, n); }
}  // namespace

StateFile::StateFile(std::string path, std::uint64_t fp, const std::vector<std::string>& keys, bool resume)
    : path_(std::move(path)), keys_(keys), finished_(keys.size()) {
  for (const auto& k : keys_)
    if (k.empty() || k.find_first_of(" \t\n") != std::string::npos)
      throw InputError(fmt::format("state file: task key '{}' must be one word", k));
  const bool exists = std::filesystem::exists(path_);
  if (!resume && exists)
    throw IoError(fmt::format("{}: the state file exists; continue it by passing resume = true, or remove it to start afresh", path_));
  resume = resume && exists;  // resuming a run that never started: start it (one command for every job submission)
  if (resume) {
    std::ifstream in(path_, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    // a line cut short by a kill: drop it (and truncate the file to the last newline)
    const auto last_nl = text.rfind('\n');
    const std::size_t keep = last_nl == std::string::npos ? 0 : last_nl + 1;
    if (keep != text.size()) {
      text.resize(keep);
      if (::truncate(path_.c_str(), off_t(keep)) != 0)
        throw IoError(fmt::format("{}: cannot drop the incomplete last line ({})", path_, std::strerror(errno)));
    }
    std::istringstream lines(text);
    std::string line;
    std::size_t lineno = 0;
    while (std::getline(lines, line)) {
      ++lineno;
      if (lineno == 1) {
        if (line != header(fp, keys_.size()))
          throw InputError(fmt::format("{}:1: the state file belongs to another run (header '{}', this run's '{}'): "
                                       "the inputs or settings differ",
                                       path_, line, header(fp, keys_.size())));
        continue;
      }
      std::istringstream ls(line);
      std::string word, key;
      std::size_t index = 0;
      if (!(ls >> word >> index >> key) || word != "task")
        throw InputError(fmt::format("{}:{}: not a 'task INDEX KEY OUTPUT' line", path_, lineno));
      if (index >= keys_.size() || keys_[index] != key)
        throw InputError(fmt::format("{}:{}: task {} '{}' is not a task of this run", path_, lineno, index, key));
      std::string rest;
      std::getline(ls, rest);
      try {
        finished_[index] = decode(rest);
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}:{}: {}", path_, lineno, e.what()));
      }
    }
    if (lineno == 0) throw InputError(fmt::format("{}:1: empty state file (no header)", path_));
  }
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(fmt::format("{}: cannot open the state file ({})", path_, std::strerror(errno)));
  if (!resume) {
    const std::string h = header(fp, keys_.size()) + "\n";
    if (::write(fd_, h.data(), h.size()) != ssize_t(h.size()) || ::fsync(fd_) != 0)
      throw IoError(fmt::format("{}: cannot write the state file ({})", path_, std::strerror(errno)));
  }
}

StateFile::~StateFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t StateFile::finished_count() const {
  std::size_t n = 0;
  for (const auto& f : finished_) n += f.has_value();
  return n;
}

void StateFile::append(std::size_t task, const Output& output) {
  if (task >= keys_.size()) throw InputError(fmt::format("state file: task {} out of range", task));
  // one write() of a whole line: O_APPEND keeps it contiguous
  const std::string line = fmt::format("task {} {} {}\n", task, keys_[task], encode(output));
  if (::write(fd_, line.data(), line.size()) != ssize_t(line.size()) || ::fsync(fd_) != 0)
    throw IoError(fmt::format("{}: cannot append task {} ({})", path_, keys_[task], std::strerror(errno)));
  finished_[task] = output;
}

}  // namespace mix::tasks
