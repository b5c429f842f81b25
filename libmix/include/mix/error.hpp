#pragma once
// Errors raised by libmix. Messages are meant for the user: they name the file,
// line, field or specimen at fault and say what would be acceptable.
#include <stdexcept>
#include <string>

namespace mix {

// Exit codes the CLI maps errors onto.
enum class ExitCode : int { ok = 0, failure = 1, bad_input = 2, numerical = 3, io = 4 };

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, ExitCode code = ExitCode::bad_input)
      : std::runtime_error(message), code_(code) {}
  ExitCode code() const noexcept { return code_; }

 private:
  ExitCode code_;
};

// Bad user input: malformed file, missing column, impossible value.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(message, ExitCode::bad_input) {}
};

// A computation that cannot produce a trustworthy number (singular fit, divergence).
class NumericalError : public Error {
 public:
  explicit NumericalError(const std::string& message) : Error(message, ExitCode::numerical) {}
};

// Files that cannot be read or written, external programs that fail.
class IoError : public Error {
 public:
  explicit IoError(const std::string& message) : Error(message, ExitCode::io) {}
};

}  // namespace mix
