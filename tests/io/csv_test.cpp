#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"

using mix::io::read_csv;

TEST_CASE("comma CSV with header, numeric and text columns", "[csv]") {
  auto t = read_csv("mix,temperature_C,S_GPa\nB34,0,1.53\nA44,-12,4.28\n", "x.csv");
  REQUIRE(t.rows() == 2);
  REQUIRE(t.columns.size() == 3);
  CHECK_FALSE(t.columns[0].is_numeric());
  CHECK(t.columns[1].is_numeric());
  CHECK(t.columns[2].value(1) == Approx(4.28).epsilon(1e-15));
  CHECK(t.columns[0].text(1) == "A44");
  CHECK(t.line[1] == 3);
}

TEST_CASE("delimiter detection, decimal comma, BOM, CRLF, comments, blank lines, quotes", "[csv]") {
  std::string s = "\xEF\xBB\xBF# exported by a lab\r\nmix;value\r\n\r\n\"B 34; x\";1,5\r\n# note\r\nA44;2,25\r\n";
  mix::io::CsvOptions o;
  o.decimal = ',';
  auto t = read_csv(s, "lab.csv", o);
  CHECK(t.delimiter == ';');
  REQUIRE(t.rows() == 2);
  CHECK(t.columns[0].text(0) == "B 34; x");
  CHECK(t.columns[1].value(0) == 1.5);
  CHECK(t.columns[1].value(1) == 2.25);
  CHECK(t.line[1] == 6);

  auto tab = read_csv("a\tb\n1\t2\n", "t.tsv");
  CHECK(tab.delimiter == '\t');
  CHECK(tab.columns[1].value(0) == 2.0);
}

TEST_CASE("quoted fields with doubled quotes and line breaks", "[csv]") {
  auto t = read_csv("name,v\n\"say \"\"hi\"\"\",1\n\"two\nlines\",2\nlast,3\n", "q.csv");
  REQUIRE(t.rows() == 3);
  CHECK(t.columns[0].text(0) == "say \"hi\"");
  CHECK(t.columns[0].text(1) == "two\nlines");
  CHECK(t.line[2] == 5);
}

TEST_CASE("exact centring keeps deviations of numbers with 13 constant leading digits", "[csv]") {
  auto t = read_csv("g,y\n1,1000000000000.4\n1,1000000000000.3\n1,1000000000000.5\n", "smls.csv");
  const auto& c = t.columns[1];
  CHECK(c.deviation[0] == 0.0);
  CHECK(c.deviation[1] == -0.1);  // the double nearest -0.1, not 0.0999755859375
  CHECK(c.deviation[2] == 0.1);
  CHECK(c.offset == 1000000000000.4);
}

TEST_CASE("scientific notation and signs", "[csv]") {
  auto t = read_csv("v\n1.5e-3\n-2E+2\n+7\n", "s.csv");
  const auto& c = t.columns[0];
  CHECK(c.value(0) == Approx(1.5e-3).epsilon(1e-15));
  CHECK(c.value(1) == -200.0);
  CHECK(c.value(2) == 7.0);
}

TEST_CASE("missing cells are NaN and reported with file:line:field", "[csv]") {
  auto t = read_csv("g,v\na,1\nb,NA\nc,\n", "m.csv");
  const auto& c = t.columns[1];
  CHECK(c.missing == 2);
  CHECK(std::isnan(c.deviation[1]));
  try {
    mix::io::complete_rows(t, {1}, false);
    FAIL("expected an error");
  } catch (const mix::InputError& e) {
    CHECK(std::string(e.what()).find("m.csv:3:2 (column 'v')") != std::string::npos);
  }
  std::size_t dropped = 0;
  auto rows = mix::io::complete_rows(t, {1}, true, &dropped);
  CHECK(rows.size() == 1);
  CHECK(dropped == 2);
}

TEST_CASE("bad input gives errors naming file, line and field", "[csv]") {
  auto message = [](const std::string& text) {
    try {
      auto t = read_csv(text, "bad.csv");
      for (std::size_t i = 0; i < t.columns.size(); ++i)
        if (t.columns[i].is_numeric()) mix::io::numeric_column(t, t.columns[i].name);
    } catch (const mix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message("a,b\n1,2\n3\n") == "bad.csv:3: 1 fields, but the header has 2 columns");
  CHECK(message("a,a\n1,2\n") == "bad.csv:1: duplicate column 'a' (fields 1 and 2)");
  CHECK(message("a,b\n1,2\n3,x4\n5,6\n") == "bad.csv:3:2 (column 'b'): 'x4' is not a number");
  CHECK(message("") == "bad.csv: no header row (the file is empty)");
  CHECK(message("a,b\n") == "bad.csv: header but no data rows");
  CHECK(message("a,b\n\"1,2\n") == "bad.csv:2: unterminated quoted field (field 1)");
  auto t = read_csv("a,b\n1,2\n", "ok.csv");
  CHECK_THROWS_WITH(t.column("c"), "ok.csv: no column 'c' (columns: a, b)");
}

TEST_CASE("sieve names such as #4 start data lines, not comments", "[csv]") {
  auto t = read_csv("sieve,passing_pct\n# a comment\n#4,61.2\n#200,5.1\n", "g.csv");
  REQUIRE(t.rows() == 2);
  CHECK(t.columns[0].text(0) == "#4");
  CHECK(t.columns[0].text(1) == "#200");
  CHECK(t.line[0] == 3);
}

TEST_CASE("value() reads back the double nearest the decimal text", "[csv]") {
  auto t = read_csv("f,table\n25,5.22\n0.01,5.23\n0.05,5.24\n1e-3,5.3\n", "v.csv");
  const auto& f = t.columns[0];
  CHECK(f.value(1) == 0.01);
  CHECK(f.value(2) == 0.05);
  CHECK(f.value(3) == 0.001);
  CHECK(t.columns[1].value(1) == 5.23);
  CHECK(t.columns[1].text(1) == "5.23");
  // Exactness of the deviations is kept for ill-conditioned data.
  auto big = read_csv("y\n1000000000000.4\n1000000000000.3\n", "b.csv");
  CHECK(big.columns[0].value(1) == 1000000000000.3);
  CHECK(big.columns[0].deviation[1] == -0.1);
}
