// Every command's --format json output validates against its schema in docs/json/
// (issue 21: "docs/json.md becomes a JSON Schema file per command ... and the tests
// validate every command's output against its schema").
//
// The validator below covers the part of JSON Schema (draft 2020-12) the schemas use:
// type (one or a list; "integer" is a number without a fraction), properties, required,
// additionalProperties (a schema), items, enum, anyOf, and $ref to "#/$defs/NAME".
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/cli_run.hpp"

namespace {

using nlohmann::json;

bool has_type(const json& v, const std::string& t) {
  if (t == "null") return v.is_null();
  if (t == "boolean") return v.is_boolean();
  if (t == "string") return v.is_string();
  if (t == "array") return v.is_array();
  if (t == "object") return v.is_object();
  if (t == "number") return v.is_number();
  if (t == "integer") {
    if (v.is_number_integer()) return true;
    return v.is_number_float() && std::trunc(v.get<double>()) == v.get<double>();
  }
  return false;
}

void validate(const json& schema, const json& root, const json& v, const std::string& at, std::vector<std::string>& errors) {
  if (schema.contains("$ref")) {
    const std::string ref = schema["$ref"];
    const std::string prefix = "#/$defs/";
    REQUIRE(ref.rfind(prefix, 0) == 0);
    validate(root["$defs"][ref.substr(prefix.size())], root, v, at, errors);
  }
  if (schema.contains("anyOf")) {
    bool any = false;
    std::vector<std::string> first;
    for (const auto& alt : schema["anyOf"]) {
      std::vector<std::string> e;
      validate(alt, root, v, at, e);
      if (e.empty()) any = true;
      else if (first.empty()) first = e;
    }
    if (!any) errors.push_back(at + ": matches none of anyOf (first: " + (first.empty() ? "" : first.front()) + ")");
  }
  if (schema.contains("type")) {
    bool ok = false;
    if (schema["type"].is_string()) ok = has_type(v, schema["type"]);
    else
      for (const auto& t : schema["type"]) ok = ok || has_type(v, t);
    if (!ok) {
      errors.push_back(at + ": " + v.dump() + " is not of type " + schema["type"].dump());
      return;
    }
  }
  if (schema.contains("enum")) {
    bool ok = false;
    for (const auto& e : schema["enum"]) ok = ok || e == v;
    if (!ok) errors.push_back(at + ": " + v.dump() + " is not one of " + schema["enum"].dump());
  }
  if (v.is_object()) {
    if (schema.contains("required"))
      for (const auto& k : schema["required"])
        if (!v.contains(k.get<std::string>())) errors.push_back(at + ": required key '" + k.get<std::string>() + "' missing");
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (schema.contains("properties") && schema["properties"].contains(it.key()))
        validate(schema["properties"][it.key()], root, it.value(), at + "." + it.key(), errors);
      else if (schema.contains("additionalProperties") && schema["additionalProperties"].is_object())
        validate(schema["additionalProperties"], root, it.value(), at + "." + it.key(), errors);
      else if (schema.contains("additionalProperties") && schema["additionalProperties"] == false)
        errors.push_back(at + ": key '" + it.key() + "' not allowed");
    }
  }
  if (v.is_array() && schema.contains("items"))
    for (std::size_t i = 0; i < v.size(); ++i)
      validate(schema["items"], root, v[i], at + "[" + std::to_string(i) + "]", errors);
}

std::vector<std::string> errors_of(const json& schema, const json& v) {
  std::vector<std::string> e;
  validate(schema, schema, v, "$", e);
  return e;
}

json schema_of(const std::string& name) {
  const std::string path = std::string(MIX_SOURCE_DIR) + "/docs/json/" + name + ".schema.json";
  REQUIRE(std::filesystem::exists(path));
  return json::parse(cli_slurp(path));  // valid JSON: no comments
}

void check_command(const std::string& schema_name, std::vector<std::string> args) {
  args.insert(args.end(), {"--format", "json"});
  std::string shown;
  for (const auto& a : args) shown += " " + a;
  INFO("mixtool" << shown);
  const auto r = run_mixtool(args);
  REQUIRE(r.code == 0);
  const json out = json::parse(r.out);
  const auto errors = errors_of(schema_of(schema_name), out);
  for (const auto& e : errors) FAIL_CHECK(e);
  CHECK(errors.empty());
}

}  // namespace

TEST_CASE("the validator rejects what its schema does not allow", "[json][schema]") {
  const json schema = json::parse(R"({
    "type": "object", "required": ["n", "groups"],
    "properties": {"n": {"type": "integer"}, "p": {"type": ["number", "null"]},
                   "groups": {"type": "array", "items": {"$ref": "#/$defs/group"}},
                   "letters": {"type": "object", "additionalProperties": {"type": "string"}}},
    "$defs": {"group": {"type": "object", "properties": {"name": {"type": "string"}}, "required": ["name"]}}})");
  CHECK(errors_of(schema, json::parse(R"({"n": 3, "p": null, "groups": [{"name": "B34"}], "letters": {"B34": "a"}})")).empty());
  CHECK(errors_of(schema, json::parse(R"({"n": 3.5, "groups": []})")).size() == 1);      // not an integer
  CHECK(errors_of(schema, json::parse(R"({"n": 3})")).size() == 1);                       // groups missing
  CHECK(errors_of(schema, json::parse(R"({"n": 3, "groups": [{"name": 7}]})")).size() == 1);
  CHECK(errors_of(schema, json::parse(R"({"n": 3, "groups": [], "letters": {"A": 1}})")).size() == 1);
  CHECK(errors_of(schema, json::parse(R"({"n": 3, "groups": [], "p": "0.05"})")).size() == 1);
}

TEST_CASE("every schema in docs/json is valid JSON with a title", "[json][schema]") {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(MIX_SOURCE_DIR) + "/docs/json")) {
    if (e.path().extension() != ".json") continue;
    INFO(e.path().string());
    const json s = json::parse(cli_slurp(e.path().string()));
    CHECK(s.contains("title"));
    CHECK(s["$schema"] == "https://json-schema.org/draft/2020-12/schema");
    ++n;
  }
  CHECK(n == 11);
}

TEST_CASE("anova and tukey output validate against their schemas", "[json][schema]") {
  check_command("anova", {"anova", "tests/data/bbr_m_value_raw.csv"});
  check_command("anova", {"anova", "tests/data/bbr_m_value_raw.csv", "--welch"});
  check_command("anova", {"anova", "datasets/bbr_creep.csv", "--summary", "--mean", "stiffness_60s_GPa_mean", "--cv",
                          "stiffness_60s_cv_pct", "--n", "n", "--sd-type", "population"});
  check_command("anova", {"anova", "tests/data/bbr_m_value_raw.csv", "--factors", "mix,temperature_C", "--simple-effects"});
  check_command("tukey", {"tukey", "tests/data/bbr_m_value_raw.csv"});
  check_command("tukey", {"tukey", "tests/data/bbr_m_value_raw.csv", "--anova"});
  check_command("tukey", {"tukey", "datasets/bbr_creep.csv", "--summary", "--mean", "m_value_60s_mean", "--cv",
                          "m_value_60s_cv_pct", "--n", "n", "--sd-type", "population"});
  check_command("pearson", {"pearson", "datasets/mixtures.csv", "--columns",
                            "design_binder_content_pct,gmm,air_voids_pct,vma_pct,nmas_mm,ndesign"});
}

TEST_CASE("volumetrics, gradation, blend, compaction output validate against their schemas", "[json][schema]") {
  check_command("volumetrics", {"volumetrics", "datasets/volumetrics_rg3.csv"});
  check_command("volumetrics", {"volumetrics", "datasets/volumetrics_rep_sp5.csv", "--p200", "2.5", "--nmas", "9.5",
                                "--traffic", "5"});
  check_command("gradation", {"gradation", "datasets/sp5_gradations.csv"});
  check_command("gradation", {"gradation", "datasets/stockpile_gradations.csv"});
  check_command("blend", {"blend", "datasets/stockpile_gradations.csv", "--target",
                          "datasets/indiana_sp5_mix_design.csv", "--proportions", "11,12,39,38"});
  check_command("blend", {"blend", "datasets/stockpile_gradations.csv", "--target",
                          "datasets/indiana_sp5_mix_design.csv"});
  check_command("compaction", {"compaction", "datasets/compaction_loose_mixes.csv", "--specimen", "SP5-1,SP5-2", "--gmm",
                               "2.431", "--gmb-final", "SP5-1=2.358,SP5-2=2.354", "--mass-g", "4800", "--ndes", "50",
                               "--traffic-esals", "0.2", "--no-figure"});
  check_command("compaction",
                {"compaction", "datasets/compaction_rep_sp5.csv", "--gmm", "2.504", "--mass-g", "4800", "--no-figure"});
}

TEST_CASE("mastercurve (fit and prediction) and dem predict output validate against their schemas", "[json][schema]") {
  const std::string saved = "/tmp/mixtool_schema_mc_" + std::to_string(getpid()) + ".json";
  check_command("mastercurve", {"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34,RG3",
                                "--save", saved});
  check_command("mastercurve", {"mastercurve", saved, "--predict", "6,10", "--predict", "20,1"});
  std::remove(saved.c_str());
  // A small specimen (60 particles, 5 gyrations): about a second of CPU.
  check_command("dem-predict", {"dem", "predict", "--gradation", "datasets/sp5_gradations.csv", "--blend", "rep_sp5",
                                "--pb", "5.7", "--gsb", "2.72", "--gb", "1.03", "--gmm", "2.504", "--particles", "60",
                                "--replicates", "1", "--gyrations", "5", "--threads", "1"});
}

TEST_CASE("design and dem calibrate output validate against their schemas", "[json][schema]") {
  // design_test.cpp's tiny design: 3 candidates x 2 Pb x 1 specimen of 30 spheres, Nmax 3 (about 2 s)
  check_command("design", {"design", "examples/design/stockpiles.csv", "--nmas", "12.5", "--gb", "1.03", "--pb", "4,8",
                           "--gse", "2.85", "--candidates", "3", "--particles", "30", "--shape", "sphere",
                           "--ninitial", "1", "--ndesign", "2", "--nmax", "3", "--target-va", "20", "--jobs", "1"});
  // Cat 3 N50 against Eq 4.4 (Table 4.2): 60 spheres, 2 gyrations, 3 evaluations (about a second)
  check_command("dem-calibrate",
                {"dem", "calibrate", "--gradation", "datasets/indiana_sp5_mix_design.csv", "--pb", "6.0", "--gsb",
                 "2.692", "--gb", "1.03", "--gmm", "2.537", "--measured-model", "datasets/compaction_model_params.csv",
                 "--curve", "Cat3:N50", "--gyrations", "2", "--particles", "60", "--shape", "sphere", "--replicates",
                 "1", "--threads", "1", "--fit", "fam_scale", "--initial-step", "0.3", "--max-evaluations", "3"});
}
