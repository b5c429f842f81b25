#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/roles.hpp"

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

TEST_CASE("a header of 200,000 columns is checked for duplicates in linear time", "[csv]") {
  // Issue 20: the duplicate-name check compared every name with every earlier one (2.4 s
  // at 40,000 columns, no answer at 1,000,000). 200,000 columns read here would take
  // minutes with it; no timing is asserted, only that it completes and still finds the
  // duplicates, by name.
  const std::size_t ncol = 200000;
  std::string header, row;
  for (std::size_t i = 0; i < ncol; ++i) {
    header += fmt::format("{}c{}", i ? "," : "", i);
    row += i ? ",1" : "1";
  }
  auto t = read_csv(header + "\n" + row + "\n", "wide.csv");
  REQUIRE(t.columns.size() == ncol);
  CHECK(t.columns.back().name == "c199999");
  CHECK(t.columns.back().value(0) == 1.0);
  // The same header with the last name repeating the one in field 100,001.
  std::string dup = header.substr(0, header.rfind(',')) + ",c100000";
  CHECK_THROWS_WITH(read_csv(dup + "\n" + row + "\n", "wide.csv"),
                    "wide.csv:1: duplicate column 'c100000' (fields 100001 and 200000)");
  // Names are compared after trimming, as before.
  CHECK_THROWS_WITH(read_csv("a, b ,b\n1,2,3\n", "t.csv"), "t.csv:1: duplicate column 'b' (fields 2 and 3)");
}

TEST_CASE("a column of infinities is numeric with bad cells, not a text column of labels", "[csv]") {
  // Issue 20: every cell 'inf' made a text column, taken as a stratum "temperature_C = inf".
  auto t = read_csv("mix,temperature_C,y\nA,inf,1\nA,inf,2\nB,-Infinity,3\nB,INF,5\n", "inf.csv");
  const auto& c = t.columns[1];
  CHECK(c.is_numeric());
  REQUIRE(c.bad_row);
  CHECK(*c.bad_row == 0);
  CHECK(c.bad_count == 4);
  CHECK_THROWS_WITH(mix::io::numeric_column(t, "temperature_C"),
                    "inf.csv:2:2 (column 'temperature_C'): 'inf' is not a finite number (infinite values are not "
                    "accepted)");
  // Role inference names the cell instead of making it a stratum (or ignoring it).
  CHECK_THROWS_WITH(mix::io::infer_roles(t, {}), Catch::StartsWith("inf.csv:2:2 (column 'temperature_C'): 'inf'"));
  mix::io::RoleRequest by;
  by.by = std::vector<std::string>{"temperature_C"};
  CHECK_THROWS_WITH(mix::io::infer_roles(t, by), Catch::StartsWith("inf.csv:2:2 (column 'temperature_C'): 'inf'"));
  // Labels that only start like "inf" stay text.
  auto labels = read_csv("g,y\ninfo,1\ninfill,2\n", "l.csv");
  CHECK_FALSE(labels.columns[0].is_numeric());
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

namespace {

// Every cell, bit for bit, and every per-column fact of two parses.
void require_same(const mix::io::Table& a, const mix::io::Table& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.columns.size() == b.columns.size());
  CHECK(a.line == b.line);
  for (std::size_t ci = 0; ci < a.columns.size(); ++ci) {
    const auto& x = a.columns[ci];
    const auto& y = b.columns[ci];
    INFO("column " << x.name);
    REQUIRE(x.kind == y.kind);
    CHECK(std::memcmp(&x.offset, &y.offset, sizeof(double)) == 0);
    CHECK(x.decimals == y.decimals);
    CHECK(x.text_decimals == y.text_decimals);
    CHECK(x.spelled == y.spelled);
    CHECK(x.missing == y.missing);
    CHECK(x.bad_row == y.bad_row);
    CHECK(x.bad_text == y.bad_text);
    CHECK(x.bad_count == y.bad_count);
    CHECK(x.levels == y.levels);
    CHECK(x.code == y.code);
    REQUIRE(x.deviation.size() == y.deviation.size());
    if (!x.deviation.empty())
      CHECK(std::memcmp(x.deviation.data(), y.deviation.data(), x.deviation.size() * sizeof(double)) == 0);
  }
}

// A lab export of `rows` rows with comment and blank lines, CRLF endings, missing
// cells, numbers with 0-6 decimals, exponents and 13 constant leading digits, and
// group levels that first appear late in the file.
std::string generated_csv(std::size_t rows, std::uint32_t seed) {
  std::string s = "# generated\nmix,temperature_C,stiffness_GPa,big,note\n";
  std::uint32_t x = seed;
  auto next = [&] { return x = x * 1664525u + 1013904223u; };  // Numerical Recipes LCG
  for (std::size_t r = 0; r < rows; ++r) {
    const std::uint32_t u = next();
    const std::size_t levels = r < rows / 2 ? 30 : 45;  // 15 levels only in the later half
    s += 'M';
    s += std::to_string(next() % levels);
    s += ',';
    s += std::to_string(static_cast<int>(u % 3) * 12 - 12);
    s += ',';
    if (u % 997 == 0) s += "NA";
    else if (u % 991 == 0) s += "";
    else if (u % 13 == 0) s += fmt::format("{}e-3", next() % 9000);
    else s += fmt::format("{}.{}", next() % 100, next() % 1000000);
    s += fmt::format(",1000000000000.{}", next() % 10);
    s += u % 5 == 0 ? ",x" : ",";
    s += u % 7 == 0 ? "\r\n" : "\n";
    if (u % 1009 == 0) s += "# a comment\n";
    if (u % 1013 == 0) s += "\n  \n";
  }
  return s;
}

mix::io::CsvOptions with_threads(unsigned threads, std::size_t min_bytes = std::size_t(4) << 20) {
  mix::io::CsvOptions o;
  o.threads = threads;
  o.parallel_min_bytes = min_bytes;
  return o;
}

std::string error_of(const std::string& text, const mix::io::CsvOptions& o) {
  try {
    auto t = read_csv(text, "big.csv", o);
    for (const auto& c : t.columns)
      if (c.is_numeric()) mix::io::numeric_column(t, c.name);
  } catch (const mix::InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("a large file parsed on several threads equals the one-pass parse, cell for cell", "[csv]") {
  const std::string text = generated_csv(200000, 1);
  REQUIRE(text.size() > (std::size_t(4) << 20));  // above the default split threshold
  const auto serial = read_csv(text, "big.csv", with_threads(1));
  CHECK(serial.parse_chunks == 1);
  CHECK(serial.columns[0].levels.size() == 45);
  CHECK(serial.columns[2].missing > 0);
  for (unsigned threads : {2u, 3u, 8u}) {
    INFO(threads << " threads");
    const auto parallel = read_csv(text, "big.csv", with_threads(threads));
    CHECK(parallel.parse_chunks == threads);
    require_same(serial, parallel);
  }
  // The automatic choice gives the same table whatever it picks.
  require_same(serial, read_csv(text, "big.csv"));
}

TEST_CASE("a file of 4 MiB or more (read mapped) equals the parse of its text, ending exactly at a page", "[csv]") {
  // The mapped read has no bytes after the file's end: a file whose size is a multiple of
  // the page size ends the mapping exactly there, so any read past the end faults.
  std::string text = generated_csv(150000, 7);
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t target = ((std::max(text.size(), std::size_t(4) << 20) + 64) / page + 1) * page;
  // pad with a last record of exactly the remaining length, ending without a newline
  const std::size_t pad = target - text.size() - std::string("M1,0,1.5,1000000000000.1,").size();
  text += "M1,0,1.5,1000000000000.1," + std::string(pad, 'x');
  REQUIRE(text.size() == target);
  const auto path =
      (std::filesystem::temp_directory_path() / ("csv_mapped_" + std::to_string(::getpid()) + ".csv")).string();
  {
    std::ofstream f(path, std::ios::binary);
    f << text;
    REQUIRE(f.good());
  }
  const auto mapped = mix::io::read_csv_file(path);
  std::filesystem::remove(path);
  require_same(mapped, read_csv(text, path));
  CHECK(mapped.columns[4].text(mapped.rows() - 1) == std::string(pad, 'x'));
}

TEST_CASE("a parallel parse splits anywhere: small inputs cut into more stretches than lines", "[csv]") {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    std::string text = generated_csv(seed % 7 + 1, seed);
    if (seed % 2 == 0) text.pop_back();  // no line break after the last record
    const auto serial = read_csv(text, "small.csv", with_threads(1));
    for (unsigned threads : {2u, 5u, 16u}) {
      const auto parallel = read_csv(text, "small.csv", with_threads(threads, 0));
      // One pass only when a numeric column has no number to centre on (all empty).
      bool centred = true;
      for (const auto& c : serial.columns)
        if (c.is_numeric() && c.missing + c.bad_count == serial.rows()) centred = false;
      CHECK(parallel.parse_chunks == (centred ? threads : 1));
      require_same(serial, parallel);
    }
  }
}

TEST_CASE("errors in a later stretch of a parallel parse name the exact line", "[csv]") {
  const std::string good = generated_csv(200000, 2);
  const auto lines = static_cast<std::size_t>(std::count(good.begin(), good.end(), '\n'));
  // A short row near the end of the file, in the last stretch.
  const std::string short_row = good + "M1,0\n" + "M2,0,1.5,1000000000000.1,\n";
  const std::string expected_short = fmt::format("big.csv:{}: 2 fields, but the header has 5 columns", lines + 1);
  CHECK(error_of(short_row, with_threads(1)) == expected_short);
  CHECK(error_of(short_row, with_threads(2)) == expected_short);
  CHECK(error_of(short_row, with_threads(3)) == expected_short);
  // A cell that is not a number in the later stretch: the row kept, the line exact.
  const std::string bad_cell = good + "M3,0,1.5x,1000000000000.1,\n";
  const std::string expected_bad = fmt::format("big.csv:{}:3 (column 'stiffness_GPa'): '1.5x' is not a number", lines + 1);
  CHECK(error_of(bad_cell, with_threads(1)) == expected_bad);
  CHECK(error_of(bad_cell, with_threads(2)) == expected_bad);
  // With a bad cell in each stretch, the first is reported.
  const std::string two_bad = "mix,temperature_C,stiffness_GPa,big,note\nM0,0,oops,1000000000000.1,\n" +
                              good.substr(good.find('\n', good.find('\n') + 1) + 1) + "M3,0,1.5x,1000000000000.1,\n";
  CHECK(error_of(two_bad, with_threads(2)) == "big.csv:2:3 (column 'stiffness_GPa'): 'oops' is not a number");
  require_same(read_csv(two_bad, "big.csv", with_threads(1)), read_csv(two_bad, "big.csv", with_threads(2)));
}

TEST_CASE("a quote anywhere keeps the one-pass parse (quoted fields may span lines)", "[csv]") {
  const std::string text = generated_csv(200000, 3) + "\"M\n1\",0,1.5,1000000000000.1,\n";
  const auto t = read_csv(text, "big.csv", with_threads(2));
  CHECK(t.parse_chunks == 1);
  CHECK(t.columns[0].text(t.rows() - 1) == "M\n1");
  require_same(read_csv(text, "big.csv", with_threads(1)), t);
}

TEST_CASE("values of very different magnitude in one column are read exactly in any order", "[csv]") {
  // Centring on a first value of 1e18 used to cancel 10.5 to 0 (offset + deviation);
  // such a column is now read uncentred, whatever the row order or the parse threads.
  const std::vector<double> x = {1e18, 10.5, 50.5, 100.5, 190.5, 1e-300, -2.5e300, 0.0};
  std::string text = "x,y\n";
  for (std::size_t i = 0; i < x.size(); ++i) text += fmt::format("{},{}\n", x[i], i + 1);
  for (unsigned threads : {1u, 3u}) {
    INFO(threads << " threads");
    const auto t = read_csv(text, "mixed.csv", with_threads(threads, 0));
    const auto& c = mix::io::numeric_column(t, "x");
    REQUIRE(t.rows() == x.size());
    for (std::size_t i = 0; i < x.size(); ++i) CHECK(c.value(i) == x[i]);
  }
  // Reversed: the small values first, the huge ones last.
  std::string reversed = "x\n";
  for (std::size_t i = x.size(); i-- > 0;) reversed += fmt::format("{}\n", x[i]);
  const auto r = read_csv(reversed, "reversed.csv");
  for (std::size_t i = 0; i < x.size(); ++i) CHECK(r.columns[0].value(x.size() - 1 - i) == x[i]);
  // A subnormal next to ordinary values
  const auto s = read_csv("x\n1\n1e-310\n3\n", "tiny.csv");
  CHECK(s.columns[0].value(1) == 1e-310);
  CHECK(s.columns[0].value(2) == 3.0);
}

TEST_CASE("numbers outside the range of a double are errors naming the cell", "[csv]") {
  auto message = [](const std::string& text) {
    try {
      (void)read_csv(text, "range.csv");
    } catch (const mix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string range = "is outside the range of a double (magnitudes 4.9e-324 to 1.8e308)";
  CHECK(message("a,b\n1,2\n3,1e999\n") == "range.csv:3:2 (column 'b'): '1e999' " + range);
  CHECK(message("a,b\n1,-1e999\n") == "range.csv:2:2 (column 'b'): '-1e999' " + range);
  CHECK(message("a\n1\n1e-400\n") == "range.csv:3:1 (column 'a'): '1e-400' " + range);
  CHECK(message("a\n1.8e308\n") == "range.csv:2:1 (column 'a'): '1.8e308' " + range);
  CHECK(message("a\n" + std::string(400, '9') + "\n") ==
        "range.csv:2:1 (column 'a'): '" + std::string(400, '9') + "' " + range);
  CHECK(message("a\n1.7976931348623157e308\n4.9e-324\n") == "no error");
}

TEST_CASE("a text column asked for numbers names its first non-numeric cell", "[csv]") {
  auto message = [](const std::string& text, const char* column) {
    try {
      const auto t = read_csv(text, "text.csv");
      (void)mix::io::numeric_column(t, column);
    } catch (const mix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Half the cells are not numbers, so the column is typed as text.
  CHECK(message("a,b\n,2\n1,2\nabc,3\n", "a") ==
        "text.csv:4:1 (column 'a'): 'abc' is not a number (non-numeric cells in the column: 1 of 2)");
  CHECK(message("a,b\nx,2\ny,3\n", "a") == "text.csv:2:1 (column 'a'): column 'a' is text ('x'), not numeric");
  // A column of infinities is numeric with bad cells (issue 20: it was a text column).
  CHECK(message("a,b\ninf,2\n", "a") ==
        "text.csv:2:1 (column 'a'): 'inf' is not a finite number (infinite values are not accepted)");
  CHECK(message("a,b\n1,2\n2,2\n-Infinity,2\n", "a") ==
        "text.csv:4:1 (column 'a'): '-Infinity' is not a finite number (infinite values are not accepted)");
}

TEST_CASE("a directory is not read as a file", "[csv]") {
  const std::string dir = MIX_SOURCE_DIR "/datasets";
  CHECK_THROWS_WITH(mix::io::read_csv_file(dir), dir + ": is a directory, not a file");
  CHECK_THROWS_WITH(mix::io::read_file(dir), dir + ": is a directory, not a file");
  CHECK_THROWS_AS(mix::io::read_csv_file(dir), mix::IoError);
}

// Issue 21, conventions: text stays text, and what spreadsheets export.
TEST_CASE("labels keep the text they were written with", "[csv][labels]") {
  // Uniform decimals: a numeric column whose text() is each cell as written.
  auto t = mix::io::read_csv("table,value\n5.22,1\n5.30,2\n5.40,3\n5.10,4\n", "t.csv");
  REQUIRE(t.column("table").is_numeric());
  CHECK(t.column("table").text(1) == "5.30");
  CHECK(t.column("table").text(2) == "5.40");
  CHECK(t.column("table").value(2) == 5.4);
  auto g = mix::io::group_codes(t, 0, {0, 1, 2, 3});
  CHECK(g.levels == std::vector<std::string>{"5.22", "5.30", "5.40", "5.10"});
  // Leading zeros, or one number spelt two ways: numbers that keep each cell's text
  // for labels and groups ("5.1" and "5.10" are two groups).
  t = mix::io::read_csv("specimen,tab,y\n007,5.1,1\n010,5.10,2\n011,5.4,3\n011,5.10,4\n", "t.csv");
  const auto& spec = t.column("specimen");
  CHECK(spec.is_numeric());
  CHECK(spec.spelled);
  CHECK(spec.text(0) == "007");
  CHECK(spec.value(1) == 10.0);
  CHECK(mix::io::numeric_column(t, "tab").value(1) == 5.1);
  CHECK(t.column("tab").text(1) == "5.10");
  g = mix::io::group_codes(t, 1, {0, 1, 2, 3});
  CHECK(g.levels == std::vector<std::string>{"5.1", "5.10", "5.4"});
  CHECK(g.code == std::vector<std::uint32_t>{0, 1, 2, 1});
  CHECK_FALSE(t.column("y").spelled);
  // The same through a parallel parse (stretches of about 1 KiB on 4 threads).
  std::string big = "specimen,table,y\n";
  for (int i = 0; i < 3000; ++i) big += fmt::format("{:03d},5.{}0,{}\n", i % 50, i % 5, i);
  mix::io::CsvOptions par;
  par.threads = 4;
  par.parallel_min_bytes = 1024;
  t = mix::io::read_csv(big, "big.csv", par);
  REQUIRE(t.parse_chunks == 4);
  CHECK(t.column("specimen").text(2999) == "049");
  CHECK(t.column("table").text(2999) == "5.40");
  CHECK(t.column("table").text(5) == "5.00");
  CHECK(t.column("specimen").value(2999) == 49.0);
  g = mix::io::group_codes(t, 0, [] { std::vector<std::size_t> r(3000); for (std::size_t i = 0; i < r.size(); ++i) r[i] = i; return r; }());
  CHECK(g.levels.size() == 50);
  CHECK(g.levels[7] == "007");
  // Measurements written with varying decimals stay numbers (shortest text).
  t = mix::io::read_csv("x\n1.5\n1.25\n2\n", "t.csv");
  CHECK(t.column("x").is_numeric());
  CHECK(t.column("x").text(1) == "1.25");
  CHECK(t.column("x").text(2) == "2");
}

TEST_CASE("empty trailing header fields are accepted when their column is empty", "[csv][excel]") {
  auto t = mix::io::read_csv("mix,rut_mm,,\nA,1.5,,\nB,2.5,,\n", "t.csv");
  CHECK(t.names() == std::vector<std::string>{"mix", "rut_mm"});
  CHECK(t.rows() == 2);
  CHECK(t.column("rut_mm").value(1) == 2.5);
  try {
    mix::io::read_csv("mix,rut_mm,,\nA,1.5,,\nB,2.5,x,\n", "t.csv");
    FAIL("no error");
  } catch (const mix::InputError& e) {
    CHECK(std::string(e.what()) == "t.csv:3:3: 'x' under a header field that is empty (name the column)");
  }
  CHECK_THROWS_WITH(mix::io::read_csv("mix,,rut\nA,,1\n", "t.csv"), "t.csv:1: header field 2 is empty");
}

TEST_CASE("column names are found without regard to case", "[csv][names]") {
  auto t = mix::io::read_csv("Mix,Gmb,gmm\nA,2.3,2.4\n", "t.csv");
  CHECK(t.column_index("mix") == 0);
  CHECK(t.column_index("GMB") == 1);
  CHECK(t.column_index("gmm") == 2);
  // Two columns differing only in case: only the exact name finds one.
  t = mix::io::read_csv("Gmb,gmb\n1,2\n", "t.csv");
  CHECK(t.column_index("gmb") == 1);
  CHECK_FALSE(t.find("GMB").has_value());
}

TEST_CASE("Windows-1252 is converted to UTF-8 and said so; other bytes are refused", "[csv][encoding]") {
  // "Température °C" and a µ in cp1252: E9, B0, B5.
  const std::string text = "mix,Temp\xE9rature \xB0" "C,note\nA,20,5 \xB5m\n";
  auto t = mix::io::read_csv(text, "t.csv");
  CHECK(t.names()[1] == "Température °C");
  CHECK(t.column("note").text(0) == "5 µm");
  REQUIRE(t.notes.size() == 1);
  CHECK(t.notes[0] == "t.csv: not UTF-8 (byte 0xE9 at line 1): read as Windows-1252 and converted to UTF-8");
  // Valid UTF-8 is read as it is, with no note.
  t = mix::io::read_csv("mix,T °C\nA,20\n", "t.csv");
  CHECK(t.notes.empty());
  // UTF-16 (a byte-order mark FF FE) is refused, not converted into mojibake.
  CHECK_THROWS_WITH(mix::io::read_csv(std::string("\xFF\xFEm\0i\0x\0", 8), "u.csv"),
                    "u.csv: the file is UTF-16 (Excel's \"Unicode Text\"), not CSV text; save it as CSV UTF-8");
  // 0x81 is undefined in Windows-1252.
  CHECK_THROWS_WITH(mix::io::read_csv("mix,x\nA\x81,1\n", "t.csv"),
                    Catch::Contains("t.csv:2: not UTF-8 (byte 0x81 at line 2) and not Windows-1252 either"));
}

TEST_CASE("with ';' between fields the decimal separator is detected and stated", "[csv][decimal]") {
  mix::io::CsvOptions o;
  o.detect_decimal = true;
  auto t = mix::io::read_csv("mix;rut_mm;n\nA;12,5;3\nB;7,25;4\n", "t.csv", o);
  CHECK(t.delimiter == ';');
  CHECK(t.column("rut_mm").value(0) == 12.5);
  CHECK(t.column("rut_mm").value(1) == 7.25);
  REQUIRE(t.notes.size() == 1);
  CHECK(t.notes[0] == "t.csv: fields separated by ';', decimal separator ',' (detected)");
  t = mix::io::read_csv("mix;rut_mm\nA;12.5\n", "t.csv", o);
  CHECK(t.column("rut_mm").value(0) == 12.5);
  CHECK(t.notes.at(0) == "t.csv: fields separated by ';', decimal separator '.' (detected)");
  // Commas: no detection, no note.
  t = mix::io::read_csv("mix,rut_mm\nA,12.5\n", "t.csv", o);
  CHECK(t.notes.empty());
}

namespace {
// Every record of `text` made to take the reader's general path: a blank before each
// line break (which the general path trims and the fast path of plain records refuses).
std::string general_path_only(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') out += i > 0 && text[i - 1] == '\r' ? "" : " ";
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') out += ' ';
    out += text[i];
  }
  return out;
}

// Records the fast path takes and nearly takes: signs, leading zeros, "5.", "-.5",
// 18 and 19 digits, CRLF after a number, text last, levels appearing late.
std::string plain_csv(std::size_t rows, std::uint32_t seed) {
  std::string s = "mix,stiffness_GPa,code,big,label\n";
  std::uint32_t x = seed;
  auto next = [&] { return x = x * 1664525u + 1013904223u; };
  const char* odd[] = {"5.", "-.5", "-0.0", "007", "123456789012345678", "1234567890123456789", "1e3", " 4.5",
                       "4.5 ", "+2", "-", ".", "NA", ""};
  for (std::size_t r = 0; r < rows; ++r) {
    const std::uint32_t u = next();
    s += fmt::format("M{}", next() % (r < rows / 2 ? 20 : 30));
    s += ',';
    s += u % 17 == 0 ? std::string(odd[next() % 14]) : fmt::format("{}{}.{:06}", u % 3 ? "" : "-", next() % 100, next() % 1000000);
    s += fmt::format(",{},{}", next() % 1000, u % 11 == 0 ? "0.000001" : "1000000000000.5");
    s += u % 19 == 0 ? ",\n" : u % 23 == 0 ? ", x\n" : fmt::format(",L{}\n", next() % 7);
    if (u % 29 == 0) s += fmt::format("M1,2.5,3,4,L1\r\n");
  }
  return s;
}
}  // namespace

TEST_CASE("the fast path for plain records reads what the general path reads, cell for cell", "[csv]") {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    for (const std::string& text : {plain_csv(5000, seed), generated_csv(5000, seed)}) {
      const auto general = read_csv(general_path_only(text), "x.csv", with_threads(1));
      require_same(general, read_csv(text, "x.csv", with_threads(1)));
      require_same(general, read_csv(text, "x.csv", with_threads(3, 1024)));
    }
  }
  // And the errors are the general path's, with the same line.
  CHECK(error_of("g,y\nA,1\nA,2\nB,x\n", with_threads(1)) == error_of("g,y\nA,1 \nA,2 \nB,x \n", with_threads(1)));
}
