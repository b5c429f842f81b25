#pragma once
// Errors raised by libmix. Messages are meant for the user: they name the file,
// line, field or specimen at fault and say what would be acceptable.
#include <exception>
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

// The same kind of error with another message, for a caller that adds where it happened
// (a project file's key, a table's column, a specimen): an InputError stays an InputError,
// and so on, and the exit code is kept.
inline std::exception_ptr with_message(const Error& e, const std::string& message) {
  if (dynamic_cast<const InputError*>(&e)) return std::make_exception_ptr(InputError(message));
  if (dynamic_cast<const NumericalError*>(&e)) return std::make_exception_ptr(NumericalError(message));
  if (dynamic_cast<const IoError*>(&e)) return std::make_exception_ptr(IoError(message));
  return std::make_exception_ptr(Error(message, e.code()));
}

[[noreturn]] inline void rethrow_with_message(const Error& e, const std::string& message) {
  std::rethrow_exception(with_message(e, message));
}

}  // namespace mix
