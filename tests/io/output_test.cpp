// Output files written whole or not at all, and one-line messages (mix/io/output.hpp;
// issue 20, defects 2 and 4).
#include <catch2/catch.hpp>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <memory>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "mix/error.hpp"
#include "mix/io/output.hpp"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mixtool_output_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("write_file writes and replaces a file, keeping its permissions", "[output]") {
  const fs::path dir = fresh_dir("replace");
  const fs::path p = dir / "out.csv";
  mix::io::write_file(p, std::string_view("first\n"));
  CHECK(slurp(p) == "first\n");
  chmod(p.c_str(), 0640);
  mix::io::write_file(p, [](std::ostream& o) { o << "second\n"; });
  CHECK(slurp(p) == "second\n");
  struct stat st {};
  REQUIRE(stat(p.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0640);
  CHECK(listing(dir) == std::set<std::string>{"out.csv"});  // no temporary left
  // Through a symbolic link the file it names is replaced, the link kept.
  fs::create_symlink(p, dir / "link.csv");
  mix::io::write_file(dir / "link.csv", std::string_view("third\n"));
  CHECK(fs::is_symlink(dir / "link.csv"));
  CHECK(slurp(p) == "third\n");
  fs::remove_all(dir);
}

TEST_CASE("write_file: a write that fails is an IoError naming the path", "[output]") {
  // A device is written in place: /dev/full reports ENOSPC on every write.
  CHECK_THROWS_WITH(mix::io::write_file("/dev/full", std::string_view("x\n")),
                    "/dev/full: cannot write (No space left on device)");
  const fs::path dir = fresh_dir("fail");
  // A directory where the file should be, and a path under a regular file (both fail for root too).
  fs::create_directory(dir / "table.csv");
  CHECK_THROWS_WITH(mix::io::write_file(dir / "table.csv", std::string_view("x\n")),
                    (dir / "table.csv").string() + ": cannot write (Is a directory)");
  std::ofstream(dir / "plain") << "x";
  CHECK_THROWS_WITH(mix::io::write_file(dir / "plain" / "out.csv", std::string_view("x\n")),
                    (dir / "plain" / "out.csv").string() + ": cannot write (Not a directory)");
  CHECK(listing(dir) == std::set<std::string>{"plain", "table.csv"});
  fs::remove_all(dir);
}

TEST_CASE("write_file: a failure half-way leaves the previous file intact", "[output]") {
  const fs::path dir = fresh_dir("half");
  const fs::path p = dir / "report.md";
  mix::io::write_file(p, std::string_view("the good one\n"));
  // A file-size limit (ulimit -f) stops the write after 100 bytes, as a full disk would.
  pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{100, 100};
    setrlimit(RLIMIT_FSIZE, &lim);
    try {
      mix::io::write_file(p, std::string(10000, 'x'));
    } catch (const mix::IoError& e) {
      _exit(std::string(e.what()) == p.string() + ": cannot write (File too large)" ? 0 : 2);
    }
    _exit(1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(slurp(p) == "the good one\n");
  CHECK(listing(dir) == std::set<std::string>{"report.md"});
  fs::remove_all(dir);
}

TEST_CASE("printable: control characters of a message on one line", "[output]") {
  CHECK(mix::io::printable("group 'a\nb'") == "group 'a\\nb'");
  CHECK(mix::io::printable("x\r\ny\tz") == "x\\r\\ny\\tz");
  CHECK(mix::io::printable(std::string("a\0b\x1b\x7f", 5)) == "a\\x00b\\x1B\\x7F");
  CHECK(mix::io::printable("°C, µm and 'quotes' kept") == "°C, µm and 'quotes' kept");
}

TEST_CASE("first_invalid_utf8 reads no byte past the end when the 32-byte steps end exactly there", "[io][utf8]") {
  // found by the ASan suite: 32 or 64 ASCII bytes ended the fast loop at n, then read p[n]
  for (std::size_t n : {32u, 64u, 40u, 33u, 8u}) {
    std::unique_ptr<char[]> buf(new char[n]);  // exactly n bytes on the heap: ASan sees p[n]
    std::memset(buf.get(), 'a', n);
    CHECK_FALSE(mix::io::first_invalid_utf8(std::string_view(buf.get(), n)).has_value());
    buf[n - 1] = char(0xB3);  // a lone continuation byte at the end is found
    CHECK(mix::io::first_invalid_utf8(std::string_view(buf.get(), n)) == n - 1);
  }
}
