// Compaction tables in inches and one column per specimen (mix/io/compaction_table.hpp;
// issue 21: "height_in and wide compaction tables ... accepted").
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "mix/error.hpp"
#include "mix/io/compaction_table.hpp"
#include "mix/io/csv.hpp"

using mix::io::compaction_long_form;
using mix::io::read_csv;

TEST_CASE("a long table in mm is returned as it is", "[compaction_table]") {
  const auto t = read_csv("specimen,gyration,height_mm\nA,1,130.2\nA,2,128.5\n", "l.csv");
  std::vector<std::string> notes;
  const auto out = compaction_long_form(t, notes);
  CHECK(out.names() == t.names());
  CHECK(notes.empty());
}

TEST_CASE("height_in is converted to height_mm (x 25.4)", "[compaction_table]") {
  const auto t = read_csv("specimen,gyration,Height_in\nA,1,5.125\nA,2,5.0\n", "i.csv");
  std::vector<std::string> notes;
  const auto out = compaction_long_form(t, notes);
  REQUIRE(out.find("height_mm"));
  CHECK(out.column("height_mm").value(0) == Approx(130.175).epsilon(1e-14));  // 5.125 in
  CHECK(out.column("height_mm").value(1) == Approx(127.0).epsilon(1e-14));
  REQUIRE(notes.size() == 1);
  CHECK(notes[0] == "i.csv: heights in inches (column 'Height_in') converted to mm (x 25.4)");
}

TEST_CASE("one height column per specimen becomes one row per specimen and gyration", "[compaction_table]") {
  const auto t = read_csv("N,SP5-1_height_mm,SP5-2_height_mm,height_in_007\n1,135.2,135.4,5.3\n2,132.2,,5.2\n",
                          "w.csv");
  std::vector<std::string> notes;
  const auto out = compaction_long_form(t, notes);
  CHECK(out.names() == std::vector<std::string>{"specimen", "gyration", "height_mm"});
  REQUIRE(out.rows() == 5);  // SP5-2 has no height at N = 2
  CHECK(out.column("specimen").text(0) == "SP5-1");
  CHECK(out.column("specimen").text(2) == "SP5-2");
  CHECK(out.column("specimen").text(3) == "007");
  CHECK(out.column("height_mm").value(1) == 132.2);
  CHECK(out.column("height_mm").value(4) == Approx(5.2 * 25.4).epsilon(1e-14));
  CHECK(out.line == std::vector<std::uint32_t>{2, 3, 2, 2, 3});  // the rows' lines in w.csv
  REQUIRE(notes.size() == 1);
  CHECK(notes[0] == "w.csv: one height column per specimen (3 specimens) read as one row per specimen and gyration; "
                    "heights in inches converted to mm (x 25.4)");
  CHECK_THROWS_WITH(compaction_long_form(read_csv("N,A_height_mm,mass_g\n1,130,4800\n", "x.csv"), notes),
                    Catch::Contains("x.csv: column 'mass_g' in a table of one height column per specimen"));
  CHECK_THROWS_WITH(compaction_long_form(read_csv("A_height_mm\n130\n", "x.csv"), notes),
                    Catch::Contains("but no gyration column"));
}

TEST_CASE("a measured curve: specimens averaged per gyration, in ascending N; bad cells named", "[compaction_table]") {
  // rows out of order, two specimens at N = 1 and 2, one at N = 5
  const auto t = read_csv("gyration,percent_gmm,specimen\n2,86.5,B\n1,84.0,A\n5,90.1,A\n1,85.0,B\n2,85.5,A\n", "m.csv");
  const auto c = mix::io::measured_curve(t);
  CHECK(c.gyration == std::vector<int>{1, 2, 5});
  REQUIRE(c.percent_gmm.size() == 3);
  CHECK(c.percent_gmm[0] == 84.5);  // (84.0 + 85.0) / 2, exact in binary
  CHECK(c.percent_gmm[1] == 86.0);
  CHECK(c.percent_gmm[2] == 90.1);
  auto err = [](const std::string& csv) {
    try {
      (void)mix::io::measured_curve(read_csv(csv, "m.csv"));
    } catch (const mix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(err("gyration,percent_gmm\n1,180\n") == "m.csv:2:2 (column 'percent_gmm'): 180 %Gmm is outside (0, 100]");
  CHECK(err("gyration,percent_gmm\n1,80\n2.5,81\n") == "m.csv:3:1 (column 'gyration'): gyration 2.5 is not a whole number >= 1");
  CHECK(err("gyration,percent_gmm\n0,80\n") == "m.csv:2:1 (column 'gyration'): gyration 0 is not a whole number >= 1");
  CHECK(err("gyration,percent_gmm\n1,NA\n").find("m.csv:2:2 (column 'percent_gmm'): missing value") == 0);
  CHECK_THROWS_AS(mix::io::measured_curve(read_csv("n,percent_gmm\n1,80\n", "m.csv")), mix::InputError);
}
