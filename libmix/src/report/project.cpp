#include "mix/report/project.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>
#include <toml.hpp>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/output.hpp"

namespace mix::report {

namespace fs = std::filesystem;

namespace {

struct KeyDef {
  const char* name;
  SettingType type;
  bool required = false;
};

using T = SettingType;

// The keys of every kind (besides id, kind, title, notes); docs/project-file.md.
const std::vector<std::pair<std::string, std::vector<KeyDef>>>& schemas() {
  static const std::vector<KeyDef> stats_keys = {
      {"data", T::path, true}, {"group", T::text},  {"responses", T::texts}, {"strata", T::texts},
      {"alpha", T::number},    {"method", T::text}, {"mean", T::text},       {"sd", T::text},
      {"cv", T::text},         {"n", T::text},      {"sd_type", T::text}};
  static const std::vector<std::pair<std::string, std::vector<KeyDef>>> s = {
      {"anova", stats_keys},
      {"tukey", stats_keys},
      {"pearson", {{"data", T::path, true}, {"columns", T::texts}, {"method", T::text}, {"alpha", T::number}}},
      {"volumetrics",
       {{"data", T::path, true}, {"nmas_mm", T::number}, {"traffic_million_esals", T::number},
        {"specimen_column", T::text}}},
      {"gradation",
       {{"data", T::path, true}, {"group", T::text}, {"nmas_mm", T::number}, {"nmps_mm", T::number},
        {"pbe_pct", T::number}, {"pb_pct", T::number}, {"gb", T::number}, {"proportions", T::numbers},
        {"optimise", T::boolean}, {"bounds", T::texts}}},
      {"compaction",
       {{"data", T::path, true}, {"ndesign", T::integer}, {"ninitial", T::integer}, {"nmax", T::integer},
        {"criteria", T::text}, {"traffic_million_esals", T::number}, {"models", T::texts},
        {"locking_rule", T::text}, {"use_percent_gmm", T::boolean}}},
      {"mastercurve", {{"data", T::path, true}, {"model", T::text}, {"shift", T::text}, {"tref_C", T::number}}},
      {"dem",
       {{"data", T::path, true}, {"blends", T::texts}, {"pb_pct", T::number, true}, {"gsb", T::number, true},
        {"gb", T::number, true}, {"gmm", T::number, true}, {"coarse_cut_mm", T::number}, {"gyrations", T::integer},
        {"particles", T::integer}, {"replicates", T::integer}, {"seed", T::integer}, {"measured", T::path}}},
      {"design",
       {{"data", T::path, true}, {"group", T::text}, {"bounds", T::texts}, {"nmas_mm", T::number, true},
        {"limits", T::path}, {"gb", T::number, true}, {"pb_pct", T::numbers, true}, {"gse", T::number},
        {"gmm", T::number}, {"gmm_pb_pct", T::number}, {"traffic_million_esals", T::number},
        {"ninitial", T::integer}, {"ndesign", T::integer}, {"nmax", T::integer}, {"target_va_pct", T::number},
        {"candidates", T::integer}, {"specimens", T::integer}, {"seed", T::integer}, {"sample_seed", T::integer},
        {"particles", T::integer}, {"shape", T::text}, {"coarse_cut_mm", T::number}}},
      {"umn-statistics", {{"datasets", T::path}}},
      {"umn-mix-design", {{"datasets", T::path}}},
      {"umn-compaction", {{"datasets", T::path}}},
      {"umn-mastercurves", {{"datasets", T::path}}},
      {"umn-dem", {{"datasets", T::path}}},
  };
  return s;
}

const std::vector<KeyDef>* schema(const std::string& kind) {
  for (const auto& [k, keys] : schemas())
    if (k == kind) return &keys;
  return nullptr;
}

const std::vector<std::string> common_study_keys = {"id", "kind", "title", "notes"};
const std::vector<std::string> report_keys = {"title", "laboratory", "author", "date", "description", "output"};
const std::vector<std::string> top_keys = {"report", "study"};

const char* type_name(SettingType t) {
  switch (t) {
    case T::text: return "a text";
    case T::number: return "a number";
    case T::integer: return "an integer";
    case T::boolean: return "true or false";
    case T::texts: return "a list of texts";
    case T::path: return "a file path (text)";
    case T::numbers: return "a list of numbers";
  }
  return "?";
}

std::string value_kind(const toml::value& v) {
  switch (v.type()) {
    case toml::value_t::boolean: return "a boolean";
    case toml::value_t::integer: return "an integer";
    case toml::value_t::floating: return "a number";
    case toml::value_t::string: return "a text";
    case toml::value_t::array: return "a list";
    case toml::value_t::table: return "a table";
    case toml::value_t::empty: return "nothing";
    default: return "a date or time";
  }
}

// Keys of a table, by line (toml11 keeps them unordered): the first error is the first in the file.
std::vector<std::pair<std::string, const toml::value*>> ordered(const toml::table& t) {
  std::vector<std::pair<std::string, const toml::value*>> out;
  for (const auto& [k, v] : t) out.emplace_back(k, &v);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const auto la = a.second->location().line(), lb = b.second->location().line();
    return la != lb ? la < lb : a.first < b.first;
  });
  return out;
}

// A message line without control characters (a key or a value may hold any byte).
std::string q_text(const std::string& s) { return fmt::format("'{}'", io::printable(s)); }

class Parser {
 public:
  explicit Parser(Project& p) : p_(p) {}

  [[noreturn]] void fail(std::size_t line, const std::string& msg) const {
    throw InputError(fmt::format("{}: {}", p_.where(line), msg));
  }

  void unknown(std::size_t line, const std::string& key, const std::vector<std::string>& valid,
               const std::string& where) const {
    std::string msg = fmt::format("unknown key {} in {}", q_text(key), where);
    if (auto n = nearest(key, valid)) msg += fmt::format("; did you mean '{}'?", *n);
    else msg += fmt::format(" (valid keys: {})", fmt::join(valid, ", "));
    fail(line, msg);
  }

  std::string text(const std::string& key, const toml::value& v, const std::string& where) const {
    if (v.is_string()) return v.as_string().str;
    if (v.is_local_date() || v.is_offset_datetime() || v.is_local_datetime()) {  // date = 2026-12-24
      std::ostringstream s;
      s << v;
      return s.str();
    }
    fail(v.location().line(), fmt::format("key '{}'{}: expected a text, not {}", key, where, value_kind(v)));
  }

  Setting setting(const std::string& key, const toml::value& v, SettingType type, const std::string& where) const {
    Setting s;
    s.type = type;
    s.line = v.location().line();
    auto wrong = [&]() {
      fail(s.line, fmt::format("key '{}'{}: expected {}, not {}", key, where, type_name(type), value_kind(v)));
    };
    switch (type) {
      case T::text:
      case T::path:
        if (!v.is_string()) wrong();
        s.text = v.as_string().str;
        if (type == T::path && s.text.empty()) fail(s.line, fmt::format("key '{}'{}: empty path", key, where));
        break;
      case T::number:
        if (v.is_integer()) s.number = static_cast<double>(v.as_integer());
        else if (v.is_floating()) s.number = v.as_floating();
        else wrong();
        if (!std::isfinite(s.number)) fail(s.line, fmt::format("key '{}'{}: not a finite number", key, where));
        break;
      case T::integer:
        if (!v.is_integer()) wrong();
        if (v.as_integer() < 0 || v.as_integer() > 1000000)
          fail(s.line, fmt::format("key '{}'{}: {} is outside 0 to 1000000", key, where, v.as_integer()));
        s.number = static_cast<double>(v.as_integer());
        break;
      case T::boolean:
        if (!v.is_boolean()) wrong();
        s.boolean = v.as_boolean();
        break;
      case T::texts:
        if (v.is_string()) {
          s.texts.push_back(v.as_string().str);
        } else if (v.is_array()) {
          for (const auto& e : v.as_array()) {
            if (!e.is_string())
              fail(e.location().line(),
                   fmt::format("key '{}'{}: expected a list of texts, found {} in it", key, where, value_kind(e)));
            s.texts.push_back(e.as_string().str);
          }
        } else {
          wrong();
        }
        break;
      case T::numbers: {
        auto num = [&](const toml::value& e) {
          double x = 0;
          if (e.is_integer()) x = static_cast<double>(e.as_integer());
          else if (e.is_floating()) x = e.as_floating();
          else
            fail(e.location().line(),
                 fmt::format("key '{}'{}: expected a list of numbers, found {} in it", key, where, value_kind(e)));
          if (!std::isfinite(x)) fail(e.location().line(), fmt::format("key '{}'{}: not a finite number", key, where));
          s.numbers.push_back(x);
        };
        if (v.is_array()) {
          for (const auto& e : v.as_array()) num(e);
        } else if (v.is_integer() || v.is_floating()) {
          num(v);
        } else {
          wrong();
        }
        break;
      }
    }
    return s;
  }

  void report_table(const toml::value& v) {
    if (!v.is_table()) fail(v.location().line(), "[report] must be a table");
    for (const auto& [key, val] : ordered(v.as_table())) {
      if (std::find(report_keys.begin(), report_keys.end(), key) == report_keys.end())
        unknown(val->location().line(), key, report_keys, "[report]");
      const std::string s = text(key, *val, " in [report]");
      if (key == "title") p_.title = s;
      else if (key == "laboratory") p_.laboratory = s;
      else if (key == "author") p_.author = s;
      else if (key == "date") p_.date = s;
      else if (key == "description") p_.description = s;
      else if (key == "output") {
        if (s.empty()) fail(val->location().line(), "key 'output' in [report]: empty path");
        p_.output = fs::path(s).is_absolute() ? fs::path(s) : p_.dir / s;
      }
    }
  }

  void study(const toml::value& v) {
    const std::size_t line = v.location().line();
    if (!v.is_table()) fail(line, "each [[study]] must be a table (write [[study]] headers)");
    const auto& t = v.as_table();
    Study s;
    s.line = line;
    auto required_text = [&](const char* key) {
      auto it = t.find(key);
      if (it == t.end()) fail(line, fmt::format("[[study]] number {} has no '{}' key", p_.studies.size() + 1, key));
      return text(key, it->second, "");
    };
    s.id = required_text("id");
    if (s.id.empty() || s.id.size() > 64 ||
        !std::all_of(s.id.begin(), s.id.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
        }))
      fail(t.at("id").location().line(),
           fmt::format("key 'id': {} must be 1 to 64 letters, digits, '-' or '_' (it names the study's files)",
                       q_text(s.id)));
    for (const auto& other : p_.studies)
      if (other.id == s.id)
        fail(t.at("id").location().line(), fmt::format("key 'id': study '{}' is already defined at line {}", s.id,
                                                       other.line));
    s.kind = required_text("kind");
    const auto* keys = schema(s.kind);
    if (!keys) {
      std::string msg = fmt::format("key 'kind': unknown study kind {}", q_text(s.kind));
      if (auto n = nearest(s.kind, study_kinds())) msg += fmt::format("; did you mean '{}'?", *n);
      else msg += fmt::format(" (kinds: {})", fmt::join(study_kinds(), ", "));
      fail(t.at("kind").location().line(), msg);
    }
    std::vector<std::string> valid = common_study_keys;
    for (const auto& k : *keys) valid.push_back(k.name);
    const std::string where = fmt::format(" of study '{}'", s.id);
    for (const auto& [key, val] : ordered(t)) {
      if (key == "id" || key == "kind") continue;
      if (key == "title" || key == "notes") {
        (key == "title" ? s.title : s.notes) = text(key, *val, where);
        continue;
      }
      const std::string& name = key;  // a structured binding is not captured before C++20 in clang 14
      auto def = std::find_if(keys->begin(), keys->end(), [&](const KeyDef& d) { return name == d.name; });
      if (def == keys->end())
        unknown(val->location().line(), key, valid, fmt::format("study '{}' (kind {})", s.id, s.kind));
      s.settings[key] = setting(key, *val, def->type, where);
    }
    for (const auto& d : *keys)
      if (d.required && !s.settings.count(d.name))
        fail(line, fmt::format("study '{}' (kind {}) needs the key '{}'", s.id, s.kind, d.name));
    if (s.title.empty()) s.title = s.id;
    p_.studies.push_back(std::move(s));
  }

 private:
  Project& p_;
};

// toml11 recurses per nesting level: a guard against a stack overflow on "[[[[[...".
// Counts brackets outside strings and comments (approximately: enough as a bound).
void check_nesting(std::string_view text, const Project& p) {
  int depth = 0;
  std::size_t line = 1;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == '\\' && quote == '"') ++i;
      else if (c == quote) quote = 0;
      continue;
    }
    if (c == '#') comment = true;
    else if (c == '"' || c == '\'') quote = c;
    else if (c == '[' || c == '{') {
      if (++depth > 32) throw InputError(fmt::format("{}: lists or tables nested deeper than 32 levels", p.where(line)));
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
}

}  // namespace

const Setting* Study::find(const std::string& key) const {
  auto it = settings.find(key);
  return it == settings.end() ? nullptr : &it->second;
}

std::string Project::where(std::size_t line) const { return fmt::format("{}:{}", file.string(), line); }

std::string Project::where(const Study& s, const std::string& key) const {
  if (const auto* v = s.find(key)) return fmt::format("{}: key '{}'", where(v->line), key);
  return fmt::format("{}: study '{}'", where(s.line), s.id);
}

std::string Project::text(const Study& s, const std::string& key, const std::string& fallback) const {
  const auto* v = s.find(key);
  return v ? v->text : fallback;
}

std::optional<double> Project::number(const Study& s, const std::string& key) const {
  const auto* v = s.find(key);
  return v ? std::optional<double>(v->number) : std::nullopt;
}

std::optional<bool> Project::boolean(const Study& s, const std::string& key) const {
  const auto* v = s.find(key);
  return v ? std::optional<bool>(v->boolean) : std::nullopt;
}

std::vector<std::string> Project::texts(const Study& s, const std::string& key) const {
  const auto* v = s.find(key);
  return v ? v->texts : std::vector<std::string>{};
}

std::vector<double> Project::numbers(const Study& s, const std::string& key) const {
  const auto* v = s.find(key);
  return v ? v->numbers : std::vector<double>{};
}

fs::path Project::existing_path(const Study& s, const std::string& key) const {
  const auto* v = s.find(key);
  if (!v) throw InputError(fmt::format("{}: study '{}' needs the key '{}'", where(s.line), s.id, key));
  const fs::path p = fs::path(v->text).is_absolute() ? fs::path(v->text) : dir / v->text;
  std::error_code ec;
  if (!fs::exists(p, ec))
    throw InputError(fmt::format("{}: key '{}': {}: file not found", where(v->line), key, p.string()));
  return p;
}

std::vector<std::string> study_kinds() {
  std::vector<std::string> out;
  for (const auto& [k, keys] : schemas()) out.push_back(k);
  return out;
}

std::vector<std::string> study_keys(const std::string& kind) {
  std::vector<std::string> out;
  if (const auto* keys = schema(kind))
    for (const auto& k : *keys) out.push_back(k.name);
  return out;
}

std::optional<std::string> nearest(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.size() > 200) return std::nullopt;
  auto lower = [](std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string w = lower(word);
  std::optional<std::string> best;
  std::size_t best_d = std::max<std::size_t>(1, (w.size() + 2) / 3) + 1;
  for (const auto& cand : candidates) {
    const std::string c = lower(cand);
    // Levenshtein distance, one row.
    std::vector<std::size_t> row(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= w.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (w[i - 1] == c[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    if (row[c.size()] < best_d) {
      best_d = row[c.size()];
      best = cand;
    }
  }
  return best;
}

Project parse_project(std::string_view text, const fs::path& file) {
  Project p;
  p.file = file;
  p.dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (text.size() > (std::size_t(1) << 20)) throw InputError(fmt::format("{}: larger than 1 MiB", file.string()));
  // TOML is UTF-8 (and toml11 3.7 reads past the end of a literal string holding a
  // malformed sequence: found by fuzz_project).
  if (const auto bad = io::first_invalid_utf8(text)) {
    const auto line = static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(*bad), '\n')) + 1;
    throw InputError(fmt::format("{}: not UTF-8 (byte 0x{:02X}); save the project file as UTF-8 text", p.where(line),
                                 static_cast<unsigned char>(text[*bad])));
  }
  check_nesting(text, p);
  toml::value root;
  try {
    std::istringstream is{std::string(text)};
    root = toml::parse(is, file.string());
  } catch (const toml::exception& e) {
    // toml11's message is several lines with a source excerpt: keep its first line, the reason.
    std::string msg = e.what();
    msg = msg.substr(0, msg.find('\n'));
    for (const char* prefix : {"[error] ", "toml::"})
      if (msg.rfind(prefix, 0) == 0) msg.erase(0, std::string_view(prefix).size());
    if (auto colon = msg.find(": "); colon != std::string::npos && colon < 40 && msg.find(' ') > colon)
      msg.erase(0, colon + 2);  // "parse_key_value_pair: ..."
    throw InputError(fmt::format("{}: TOML syntax error: {}", p.where(e.location().line()), io::printable(msg)));
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: not a TOML file ({})", file.string(), io::printable(e.what())));
  }
  Parser parser(p);
  if (!root.is_table()) throw InputError(fmt::format("{}: not a TOML table", file.string()));
  for (const auto& [key, val] : ordered(root.as_table())) {
    if (key == "report") parser.report_table(*val);
    else if (key == "study") {
      if (!val->is_array()) parser.fail(val->location().line(), "'study' must be an array of tables: write [[study]]");
      for (const auto& s : val->as_array()) parser.study(s);
    } else {
      parser.unknown(val->location().line(), key, top_keys, "the project file (top level)");
    }
  }
  if (p.studies.empty()) throw InputError(fmt::format("{}: no [[study]] in the project file", file.string()));
  return p;
}

Project read_project(const fs::path& file_or_dir) {
  fs::path file = file_or_dir;
  std::error_code ec;
  if (fs::is_directory(file_or_dir, ec)) {
    file = file_or_dir / "mixtool.toml";
    if (!fs::exists(file, ec))
      throw InputError(fmt::format("{}: no project file mixtool.toml in this folder (write one with 'mixtool init {}')",
                                   file_or_dir.string(), file_or_dir.string()));
  } else if (!fs::exists(file, ec)) {
    throw IoError(fmt::format("{}: project file not found", file.string()));
  }
  return parse_project(io::read_file(file.string()), file);
}

}  // namespace mix::report
