// Gradations from a table (mix::io::gradations_from_table).
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/gradation_table.hpp"

namespace io = mix::io;

// The library names its own parameter, not the CLI's --group (issue 24, item 3).
TEST_CASE("gradations_from_table: grouping by the sieve or % passing column names group_column", "[io][gradation]") {
  const auto t = io::read_csv("blend,sieve_mm,percent_passing\nA,12.5,98.9\nA,4.75,60.1\n", "g.csv");
  CHECK_THROWS_WITH(io::gradations_from_table(t, "percent_passing"),
                    Catch::StartsWith("g.csv: group_column 'percent_passing' is the % passing column;"));
  CHECK_THROWS_WITH(io::gradations_from_table(t, "sieve_mm"),
                    Catch::StartsWith("g.csv: group_column 'sieve_mm' is the sieve column;"));
}

TEST_CASE("gradations_from_table: long and wide tables, sieve names, weights and per-stockpile gravities",
          "[io][gradation]") {
  // Long, grouped by the stockpile column, rows in any order: each gradation largest sieve first.
  const auto l = io::read_csv("stockpile,sieve,percent_passing,weight,gsb\n"
                              "ca,#4,10,1,2.70\nca,1/2in,90,2,\nfa,#4,95,1,2.60\nfa,#200,5,3,2.60\n",
                              "s.csv");
  const auto set = io::gradations_from_table(l);
  REQUIRE(set.gradations.size() == 2);
  CHECK(set.gradations[0].name == "ca");
  CHECK(set.gradations[0].size_mm == std::vector<double>{12.5, 4.75});
  CHECK(set.gradations[0].percent_passing == std::vector<double>{90.0, 10.0});
  CHECK(set.weights[0] == std::vector<double>{2.0, 1.0});
  CHECK(set.gsb[0] == 2.70);
  CHECK(set.gsb[1] == 2.60);
  CHECK_FALSE(set.gsa[0]);
  CHECK(set.first_line == std::vector<std::uint32_t>{2, 4});
  CHECK(set.gradations[1].size_mm == std::vector<double>{4.75, 0.075});
  // Wide: one gradation per numeric column; without a group column, the file's stem.
  const auto w = io::gradations_from_table(io::read_csv("sieve_mm,A,B\n12.5,100,90\n0.075,6,4\n", "w.csv"));
  REQUIRE(w.gradations.size() == 2);
  CHECK(w.gradations[1].name == "B");
  CHECK(w.gradations[1].percent_passing == std::vector<double>{90.0, 4.0});
  CHECK(io::gradations_from_table(io::read_csv("sieve_mm,percent_passing\n12.5,100\n", "dir/one.csv"))
            .gradations[0].name == "one");
}

TEST_CASE("gradations_from_table: errors name file, line and field", "[io][gradation]") {
  CHECK_THROWS_WITH(io::gradations_from_table(io::read_csv("mesh,percent_passing\n4,10\n", "m.csv")),
                    Catch::StartsWith("m.csv: no sieve column (sieve_mm in mm, or sieve with names such as #4;"));
  CHECK_THROWS_WITH(io::gradations_from_table(io::read_csv("sieve_mm,percent_passing\n12.5,100\n4.75,\n", "e.csv")),
                    Catch::StartsWith("e.csv:3") && Catch::Contains("empty % passing"));
  CHECK_THROWS_WITH(
      io::gradations_from_table(io::read_csv("stockpile,sieve_mm,percent_passing,gsb\nA,12.5,100,2.6\nA,4.75,50,2.7\n", "g.csv")),
      Catch::StartsWith("g.csv:3") && Catch::Contains("gsb 2.7 differs from 2.6 on an earlier row of 'A'"));
  CHECK_THROWS_AS(io::gradations_from_table(io::read_csv("sieve_mm,percent_passing\n12.5,100\n4.75,120\n", "p.csv")),
                  mix::InputError);
}
