#pragma once
// Text for output: messages on one line.
#include <string>
#include <string_view>

namespace mix::io {

// `s` on one line, for messages: control characters (a line break inside a quoted
// label) are written as \n, \r, \t or \xHH. Every error the CLI prints goes through it.
std::string printable(std::string_view s);

}  // namespace mix::io
