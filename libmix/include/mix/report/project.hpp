#pragma once
// The project file of `mixtool report` (TOML): the report's title page and its
// studies, each a kind (anova, tukey, pearson, volumetrics, gradation, compaction, mastercurve, dem,
// design, or one of the UMN reproduction's sections) with its inputs. Every key is checked
// against the kind's list (docs/project-file.md): an unknown key, a wrong type or a
// missing required key is an InputError "FILE:LINE: ..." naming the key, with the
// nearest valid key suggested for a misspelling. Paths resolve against the folder of
// the project file.
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mix::report {

enum class SettingType { text, number, integer, boolean, texts, path, numbers };

struct Setting {
  SettingType type = SettingType::text;
  std::size_t line = 0;            // of the key in the project file
  std::string text;                // text, path (as written)
  double number = 0;               // number, integer
  bool boolean = false;
  std::vector<std::string> texts;  // a list of text (a single text is a list of one)
  std::vector<double> numbers;     // a list of numbers (a single number is a list of one)
};

struct Study {
  std::string id, kind, title, notes;
  std::size_t line = 0;                      // of the [[study]] header
  std::map<std::string, Setting> settings;   // every key but id, kind, title, notes

  const Setting* find(const std::string& key) const;
  bool has(const std::string& key) const { return find(key) != nullptr; }
};

struct Project {
  std::filesystem::path file;      // the project file as named
  std::filesystem::path dir;       // its folder: relative paths resolve against it
  std::string title = "mixtool report", laboratory, author, date, description;
  std::optional<std::filesystem::path> output;  // [report] output, resolved
  std::vector<Study> studies;

  // "FILE:LINE" of a line of the project file.
  std::string where(std::size_t line) const;
  // "FILE:LINE: key 'KEY'" of a study's key (the study's header line when absent).
  std::string where(const Study& s, const std::string& key) const;
  // A study's value, typed; `fallback` when the key is absent.
  std::string text(const Study& s, const std::string& key, const std::string& fallback = {}) const;
  std::optional<double> number(const Study& s, const std::string& key) const;
  std::optional<bool> boolean(const Study& s, const std::string& key) const;
  std::vector<std::string> texts(const Study& s, const std::string& key) const;
  std::vector<double> numbers(const Study& s, const std::string& key) const;
  // A path key resolved against `dir`; InputError "FILE:LINE: key 'data': PATH: file not found".
  std::filesystem::path existing_path(const Study& s, const std::string& key) const;
};

// The study kinds, in documentation order, and the keys each takes (besides id,
// kind, title and notes).
std::vector<std::string> study_kinds();
std::vector<std::string> study_keys(const std::string& kind);

// Parses and validates a project file's text; `file` names it in messages and its
// folder is the base of relative paths. Never reads another file.
Project parse_project(std::string_view text, const std::filesystem::path& file);
// Reads FILE, or DIR/mixtool.toml for a directory.
Project read_project(const std::filesystem::path& file_or_dir);

// `mixtool init DIR`: a commented project file proposing one study per CSV file of
// DIR (sorted by name), from its columns: compaction (gyration + height_mm or
// percent_gmm), mastercurve (temperature + frequency or time + modulus), volumetrics
// (gmm + gmb), anova on summary rows (COL_mean + COL_sd or COL_cv + n), otherwise
// tukey on raw replicates with the roles `mixtool anova` infers, and pearson as well
// when there are two or more responses. Every inferred value is marked "guessed".
// `proposals` receives "FILE: KIND" per study. InputError when DIR holds no CSV file.
std::string propose_project(const std::filesystem::path& dir, std::vector<std::string>* proposals = nullptr);

// The candidate nearest to `word` by edit distance, when it is close enough to be a
// likely misspelling (at most a third of its letters differ).
std::optional<std::string> nearest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace mix::report
