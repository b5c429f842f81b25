// Fuzz target: the project file of `mixtool report` (mix::report::parse_project) on
// any bytes. Errors must be mix::InputError with a one-line message naming the
// file; a parsed project must keep the parser's promises (known kinds, unique ids,
// only the kind's keys, lines within the file).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <string_view>

#include "mix/error.hpp"
#include "mix/report/project.hpp"

namespace {

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_project: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  try {
    const auto p = mix::report::parse_project(text, "fuzz/mixtool.toml");
    if (p.studies.empty()) broken("a project without studies");
    const auto kinds = mix::report::study_kinds();
    std::set<std::string> ids;
    for (const auto& s : p.studies) {
      if (std::find(kinds.begin(), kinds.end(), s.kind) == kinds.end()) broken("unknown kind accepted");
      if (!ids.insert(s.id).second) broken("duplicate id accepted");
      if (s.id.empty() || s.id.size() > 64) broken("bad id length accepted");
      if (s.line < 1 || s.line > lines) broken("study line outside the file");
      const auto keys = mix::report::study_keys(s.kind);
      for (const auto& [k, v] : s.settings) {
        if (std::find(keys.begin(), keys.end(), k) == keys.end()) broken("a key outside the kind's list");
        if (v.line < 1 || v.line > lines) broken("key line outside the file");
        (void)p.where(s, k);
      }
    }
  } catch (const mix::InputError& e) {
    const std::string m = e.what();
    if (m.rfind("fuzz/mixtool.toml", 0) != 0) broken("error does not start with the file name");
    if (m.find('\n') != std::string::npos) broken("error message is not one line");
  }
  return 0;
}
