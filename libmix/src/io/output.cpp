#include "mix/io/output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <sstream>
#include <string>

#include "mix/error.hpp"

namespace mix::io {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& path, const char* what, int err) {
  throw IoError(fmt::format("{}: {} ({})", printable(path.string()), what, std::strerror(err)));
}

// Writes all of `text` to `fd`; false (errno set) on a failed or short write.
bool write_all(int fd, std::string_view text) {
  while (!text.empty()) {
    const ssize_t n = ::write(fd, text.data(), text.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) {
      errno = EIO;
      return false;
    }
    text.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

std::atomic<unsigned> g_counter{0};

}  // namespace

std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02X}", u);
    else out += c;
  }
  return out;
}

std::optional<std::size_t> first_invalid_utf8(std::string_view s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    // ASCII 32 bytes at a time (four words or-ed: one test), then eight.
    while (n - i >= 32) {
      std::uint64_t v[4];
      std::memcpy(v, p + i, 32);
      if (((v[0] | v[1] | v[2] | v[3]) & 0x8080808080808080ull) != 0) break;
      i += 32;
    }
    if (i == n) break;  // the 32-byte steps can end exactly at the end
    if (n - i >= 8) {  // eight ASCII bytes at a time
      std::uint64_t v;
      std::memcpy(&v, p + i, 8);
      if ((v & 0x8080808080808080ull) == 0) {
        i += 8;
        continue;
      }
    }
    const unsigned char c = p[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    if (len == 0 || i + len > n) return i;
    for (std::size_t k = 1; k < len; ++k)
      if ((p[i + k] & 0xC0) != 0x80) return i;
    if ((c == 0xE0 && p[i + 1] < 0xA0) || (c == 0xED && p[i + 1] > 0x9F) || (c == 0xF0 && p[i + 1] < 0x90) ||
        (c == 0xF4 && p[i + 1] > 0x8F))
      return i;  // overlong, surrogate or beyond U+10FFFF
    i += len;
  }
  return std::nullopt;
}

fs::path temporary_beside(const fs::path& path) {
  const std::string name = path.filename().string();
  const auto dot = name.rfind('.');
  const std::string ext = dot == std::string::npos || dot == 0 ? std::string() : name.substr(dot);
  const std::string stem = dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
  return path.parent_path() /
         fmt::format(".{}.tmp{}-{}{}", stem, static_cast<long>(::getpid()), g_counter++, ext);
}

void replace_with(const fs::path& temporary, const fs::path& path) {
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::error_code ec;
    fs::remove(temporary, ec);
    fail(path, "cannot write", err);
  }
}

namespace {
// A written temporary and the file it is to replace.
struct Staged {
  fs::path temporary, target;
};

// write_file up to the rename: the text in a temporary beside the target (nullopt when
// the target is not a regular file and was written in place).
std::optional<Staged> stage(const fs::path& path, std::string_view text) {
  // Not a regular file (a device, a FIFO): written in place; a symbolic link is
  // followed so that the file it names is replaced, not the link.
  struct stat st {};
  fs::path target = path;
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      if (S_ISDIR(st.st_mode)) fail(path, "cannot write", EISDIR);
      const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd < 0) fail(path, "cannot write", errno);
      const bool ok = write_all(fd, text);
      const int err = errno;
      if (::close(fd) != 0 && ok) fail(path, "cannot write", errno);
      if (!ok) fail(path, "cannot write", err);
      return std::nullopt;
    }
    std::error_code ec;
    if (fs::is_symlink(path, ec)) target = fs::canonical(path, ec);
    if (ec) target = path;
  }
  const fs::path tmp = temporary_beside(target);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(path, "cannot write", errno);
  auto abandon = [&](int err) {
    std::error_code ec;
    fs::remove(tmp, ec);
    fail(path, "cannot write", err);
  };
  // An existing file keeps its permissions.
  if (::stat(target.c_str(), &st) == 0 && S_ISREG(st.st_mode)) (void)::fchmod(fd, st.st_mode & 07777);
  if (!write_all(fd, text)) {
    const int err = errno;
    ::close(fd);
    abandon(err);
  }
  if (::close(fd) != 0) abandon(errno);
  return Staged{tmp, target};
}
}  // namespace

void write_file(const fs::path& path, std::string_view text) {
  if (const auto s = stage(path, text)) replace_with(s->temporary, s->target);
}

void write_files(const std::vector<std::pair<fs::path, std::string>>& files) {
  std::vector<Staged> staged;
  try {
    for (const auto& [path, text] : files)
      if (auto s = stage(path, text)) staged.push_back(std::move(*s));
  } catch (...) {
    std::error_code ec;
    for (const auto& s : staged) fs::remove(s.temporary, ec);
    throw;
  }
  for (std::size_t i = 0; i < staged.size(); ++i) {
    try {
      replace_with(staged[i].temporary, staged[i].target);
    } catch (...) {
      std::error_code ec;
      for (std::size_t k = i + 1; k < staged.size(); ++k) fs::remove(staged[k].temporary, ec);
      throw;
    }
  }
}

void write_file(const fs::path& path, const std::function<void(std::ostream&)>& fill) {
  std::ostringstream s;
  fill(s);
  write_file(path, s.view());
}

}  // namespace mix::io
