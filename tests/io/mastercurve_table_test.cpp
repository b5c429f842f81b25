// Master-curve points from a tidy table (mix::io::mastercurve_points_from_table).
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/mastercurve_table.hpp"

namespace io = mix::io;

TEST_CASE("Tidy table reading: columns, units, file:line errors", "[io][mastercurve]") {
  using io::read_csv;
  auto t = io::mastercurve_points_from_table(read_csv("temperature_C,time_s,stiffness_MPa\n-12,8,900\n-12,60,500\n", "s.csv"));
  CHECK(t.creep);
  CHECK(t.unit == "MPa");
  REQUIRE(t.sets.size() == 1);
  CHECK(t.sets[0].mix == "all");
  CHECK(t.sets[0].lines[1] == 3);
  try {
    io::mastercurve_points_from_table(read_csv("mix,temperature_C,frequency_Hz,estar_GPa\nA,6,10,1.2\nA,6,0,1.0\n", "e.csv"));
    FAIL("expected an error");
  } catch (const mix::InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("e.csv:3:3 (column 'frequency_Hz'): frequency must be positive, not 0"));
  }
  try {
    io::mastercurve_points_from_table(read_csv("mix,temperature_C,frequency_Hz,estar_GPa\nA,6,10,-1.2\n", "e.csv"));
    FAIL("expected an error");
  } catch (const mix::InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("e.csv:2:4 (column 'estar_GPa'): |E*| must be positive, not -1.2"));
  }
  CHECK_THROWS_WITH(io::mastercurve_points_from_table(read_csv("temperature_C,frequency_Hz,E\n6,10,1\n", "x.csv")),
                    Catch::Contains("needs a estar_GPa / estar_MPa / estar_ksi / estar_psi column (modulus in GPa, "
                                    "MPa, ksi or psi)"));
  // Issue 21: |E*| in psi, ksi, MPa or GPa by the column's suffix, in any case; the fit
  // is in log10 of the modulus, so in that unit.
  for (const char* unit : {"psi", "ksi", "MPa", "GPa"}) {
    INFO(unit);
    auto d = io::mastercurve_points_from_table(read_csv(fmt::format("Mix,Temperature_C,frequency_hz,EStar_{}\nA,6,10,1450\nA,6,1,900\n", unit), "u.csv"));
    CHECK(d.unit == unit);
    CHECK_FALSE(d.creep);
    REQUIRE(d.sets.size() == 1);
    CHECK(d.sets[0].points[0].modulus == 1450.0);
  }
  CHECK(io::mastercurve_points_from_table(read_csv("temperature_C,time_s,stiffness_psi\n-12,8,900\n-12,60,500\n", "s.csv")).unit == "psi");
}
