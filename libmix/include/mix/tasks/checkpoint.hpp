#pragma once
// The state file of a resumable run (`--state FILE`, `--resume`): a header naming the
// run's fingerprint (a hash of its inputs), then one line per finished task, appended
// and flushed to the disk as the task completes:
//   # mixtool state v1 fingerprint <16 hex> tasks <count>
//   task <index> <key> <encoded output>
// A line cut short by a kill (no newline) is dropped on resume.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mix/tasks/runner.hpp"

namespace mix::tasks {

// FNV-1a, 64 bit, of a canonical text of the inputs.
std::uint64_t fingerprint(const std::string& canonical_text);

class StateFile {
 public:
  // resume = false: the file must not exist (IoError naming it otherwise), it is created
  // with the header. resume = true: when it exists it must carry the same fingerprint
  // and task count, and its finished tasks are read (each must have the key of its
  // index); when it does not, it is created as for a new run.
  StateFile(std::string path, std::uint64_t fingerprint, const std::vector<std::string>& keys, bool resume);
  ~StateFile();
  StateFile(const StateFile&) = delete;
  StateFile& operator=(const StateFile&) = delete;

  // Finished tasks read on resume (size = task count; empty optionals to run).
  const std::vector<std::optional<Output>>& finished() const { return finished_; }
  std::size_t finished_count() const;
  // Appends one finished task and flushes it to the disk (fsync).
  void append(std::size_t task, const Output& output);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> keys_;
  std::vector<std::optional<Output>> finished_;
  int fd_ = -1;
};

}  // namespace mix::tasks
