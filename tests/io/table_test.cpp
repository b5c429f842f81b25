// Output tables (mix/io/table.hpp): the conventions of issue 21 that every subcommand
// inherits — shortest round-trip numbers and integers as integers in JSON, one
// missing token per format, no "#" title line in CSV unless asked, and units as
// LaTeX in TeX output.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "mix/error.hpp"
#include "mix/io/table.hpp"

using mix::io::Cell;
using mix::io::Document;
using mix::io::Format;
using mix::io::TextTable;

namespace {

std::string rendered(const Document& doc, Format f, mix::io::RenderOptions o = {}) {
  std::ostringstream s;
  mix::io::render(doc, f, s, o);
  return s.str();
}

Document two_tables() {
  Document d;
  TextTable a;
  a.title = "First";
  a.header = {"mix", "value"};
  a.rows.push_back({Cell("B34"), Cell::fixed(1.5, 2)});
  TextTable b;
  b.title = "Second";
  b.header = {"mix", "n"};
  b.rows.push_back({Cell("B44"), Cell::integer(3)});
  d.tables = {a, b};
  return d;
}

}  // namespace

TEST_CASE("json_text: shortest round-trip numbers, whole numbers as integers, NaN as null", "[table][json]") {
  nlohmann::json j;
  j["df"] = 2.0;                 // a count stored as a double
  j["n"] = 5;
  j["mean"] = 20.8 / 5;          // 4.16 computed: the double nearest 4.16 is not 20.8/5
  j["diff"] = -1.28;
  j["p"] = 1.41e-3;
  j["tiny"] = 1e-300;
  j["big"] = 1e20;               // beyond 2^53: not turned into an integer
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  j["neg_zero"] = -0.0;
  j["list"] = nlohmann::json::array({1.0, 0.1, "007"});
  j["empty"] = nlohmann::json::object();
  const std::string text = mix::io::json_text(j);
  CHECK(text.find("\"df\": 2,") != std::string::npos);
  CHECK(text.find("\"n\": 5,") != std::string::npos);
  CHECK(text.find("\"diff\": -1.28,") != std::string::npos);
  CHECK(text.find("\"p\": 0.00141,") != std::string::npos);
  CHECK(text.find("\"tiny\": 1e-300\n") != std::string::npos);
  CHECK(text.find("\"big\": 1e+20,") != std::string::npos);
  CHECK(text.find("\"nan\": null,") != std::string::npos);
  CHECK(text.find("\"neg_zero\": 0") != std::string::npos);
  CHECK(text.find("\"empty\": {}") != std::string::npos);
  CHECK(text.find("    1,\n    0.1,\n    \"007\"\n") != std::string::npos);
  // The text is JSON that reads back to the same values, each double exactly.
  const auto back = nlohmann::json::parse(text);
  CHECK(back["df"].is_number_integer());
  CHECK(back["mean"].get<double>() == 20.8 / 5);
  CHECK(back["p"].get<double>() == 1.41e-3);
  CHECK(back["nan"].is_null());
  // The layout of nlohmann's dump(2), which the output had before.
  nlohmann::json plain = {{"a", {1, 2}}, {"b", "x"}, {"c", {{"d", nullptr}}}};
  CHECK(mix::io::json_text(plain) == plain.dump(2));
}

TEST_CASE("one missing token: empty in CSV, em dash in text and Markdown, --- in TeX", "[table][missing]") {
  Document d;
  TextTable t;
  t.header = {"mix", "a", "b", "c", "d"};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  t.rows.push_back({Cell("B34"), Cell::missing(), Cell::fixed(nan, 2), Cell("-"), Cell::sig(nan, 3)});
  t.rows.push_back({Cell("B44"), Cell::fixed(1.25, 2), Cell::fixed(2, 1), Cell::integer(7), Cell::sci(0.5, 2)});
  d.tables = {t};
  CHECK(rendered(d, Format::csv) == "mix,a,b,c,d\nB34,,,,\nB44,1.25,2,7,0.5\n");
  const std::string text = rendered(d, Format::text);
  CHECK(text.find("NaN") == std::string::npos);
  // Right-aligned: a missing cell does not make a numeric column text.
  CHECK(text == "mix     a    b  c         d\n---------------------------\nB34     —    —  —         —\n"
                 "B44  1.25  2.0  7  5.00E-01\n");
  const std::string md = rendered(d, Format::md);
  CHECK(md.find("| B34 | — | — | — | — |") != std::string::npos);
  const std::string tex = rendered(d, Format::tex);
  CHECK(tex.find("B34 & --- & --- & --- & --- \\\\") != std::string::npos);
}

TEST_CASE("CSV: no '#' title line unless csv_comments", "[table][csv]") {
  const Document d = two_tables();
  CHECK(rendered(d, Format::csv) == "mix,value\nB34,1.5\n\nmix,n\nB44,3\n");
  mix::io::RenderOptions o;
  o.csv_comments = true;
  CHECK(rendered(d, Format::csv, o) == "# First\nmix,value\nB34,1.5\n\n# Second\nmix,n\nB44,3\n");
}

TEST_CASE("tex_escape: units and symbols as LaTeX", "[table][tex]") {
  CHECK(mix::io::tex_escape("T ≤ 20 °C") == "T $\\le$ 20 $^{\\circ}$C");
  CHECK(mix::io::tex_escape("±0.5 mm²") == "$\\pm$0.5 mm$^{2}$");
  CHECK(mix::io::tex_escape("R² ≥ 0.9; σ × 2 — 5%") == "R$^{2}$ $\\ge$ 0.9; $\\sigma$ $\\times$ 2 --- 5\\%");
  CHECK(mix::io::tex_escape("a_b & c") == "a\\_b \\& c");
}

TEST_CASE("table_names: the id, else the title, lowercased to [a-z0-9_], unique", "[table][csv]") {
  Document d;
  auto table = [](std::string id, std::string title) {
    TextTable t;
    t.id = std::move(id);
    t.title = std::move(title);
    return t;
  };
  d.tables = {table("compaction_points", "ignored"), table("", "Tukey HSD (α = 0.05), °C"), table("", ""),
              table("Points", ""), table("points", ""), table("", "--")};
  CHECK(mix::io::table_names(d) ==
        std::vector<std::string>{"compaction_points", "tukey_hsd_0_05_c", "table", "points", "points_2", "table_2"});
}

TEST_CASE("long_table: a leading table column over tables that share a header, refused otherwise", "[table][csv]") {
  Document d = two_tables();
  d.tables[1].header = {"mix", "value"};
  d.tables[1].rows[0][1] = Cell::fixed(2.25, 2);
  mix::io::RenderOptions o;
  o.csv_long = true;
  CHECK(rendered(d, Format::csv, o) == "table,mix,value\nfirst,B34,1.5\nsecond,B44,2.25\n");
  o.csv_comments = true;  // no title line: the table column says it
  CHECK(rendered(d, Format::csv, o) == "table,mix,value\nfirst,B34,1.5\nsecond,B44,2.25\n");
  d.tables[1].header = {"mix", "n"};
  try {
    (void)mix::io::long_table(d);
    FAIL("headers differ");
  } catch (const mix::InputError& e) {
    CHECK(std::string(e.what()) ==
          "the tables do not share one header: 'first' has columns 'mix', 'value'; 'second' has 'mix', 'n'");
  }
}

TEST_CASE("write_csv_tables: one file per table, all or none", "[table][csv]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mixtool_table_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto files = mix::io::write_csv_tables(dir / "sub", two_tables());
  REQUIRE(files == std::vector<fs::path>{dir / "sub" / "first.csv", dir / "sub" / "second.csv"});
  std::ifstream a(files[0]), b(files[1]);
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  CHECK(sa.str() == "mix,value\nB34,1.5\n");
  CHECK(sb.str() == "mix,n\nB44,3\n");
  // second.csv blocked by a directory: first.csv keeps its old text
  fs::remove(files[1]);
  fs::create_directory(files[1]);
  std::ofstream(files[0]) << "old\n";
  CHECK_THROWS_AS(mix::io::write_csv_tables(dir / "sub", two_tables()), mix::IoError);
  std::ifstream again(files[0]);
  std::string line;
  std::getline(again, line);
  CHECK(line == "old");
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "sub")) ++n;
  CHECK(n == 2);  // no temporary left
  fs::remove_all(dir);
}
