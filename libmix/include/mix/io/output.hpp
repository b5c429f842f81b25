#pragma once
// Output files that are either written whole or not at all. Every writer of the
// library and the CLI goes through write_file: the text goes to a temporary in the
// target's directory, is flushed and closed with every step checked, and is then
// renamed over the target, so a full disk or an unwritable directory is an IoError
// naming the path and never leaves a truncated file where a good one was.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mix::io {

// Writes `text` to `path` as above. A path that exists and is not a regular file
// (/dev/stdout, a FIFO, a terminal) is written in place, each write checked.
void write_file(const std::filesystem::path& path, std::string_view text);
// Several files written together: every text goes to its temporary first, and only when
// all are written are they renamed into place, so a failure while writing (a full disk, a
// directory in the way of one name) leaves every regular target as it was. Not atomic as
// a set: a rename refused after earlier ones succeeded (a target made unreplaceable in
// the meantime) leaves those replaced, and the error names the target; a non-regular
// target (a FIFO, a device) is written in place while staging.
void write_files(const std::vector<std::pair<std::filesystem::path, std::string>>& files);
// The same with the text produced by `fill` (rendered in memory first).
void write_file(const std::filesystem::path& path, const std::function<void(std::ostream&)>& fill);

// For files another program writes (gnuplot's images): a fresh name in the same
// directory ending as `path` ends (the extension selects gnuplot's terminal), and the
// rename of that temporary over `path` (IoError naming `path` when it fails; the
// temporary is removed).
std::filesystem::path temporary_beside(const std::filesystem::path& path);
void replace_with(const std::filesystem::path& temporary, const std::filesystem::path& path);

// `s` on one line, for messages: control characters (a line break inside a quoted
// label) are written as \n, \r, \t or \xHH. Every error the CLI prints goes through it.
std::string printable(std::string_view s);

// The offset of the first byte of `s` that is not part of well-formed UTF-8 (overlong
// forms, surrogates and code points beyond U+10FFFF included), if any.
std::optional<std::size_t> first_invalid_utf8(std::string_view s);

}  // namespace mix::io
