// Specimens from a table (mix::io::specimen_columns, specimen_input): the datasets'
// column names and the aliases land in their SpecimenInput fields.
#include <catch2/catch.hpp>

#include <string>

#include "mix/io/csv.hpp"
#include "mix/io/volumetrics_table.hpp"

namespace io = mix::io;

namespace {

io::Table dataset(const std::string& name) { return io::read_csv_file(std::string(MIX_SOURCE_DIR) + "/datasets/" + name); }

}  // namespace

TEST_CASE("column mapping: the datasets' names and the aliases, whatever the case", "[io][volumetrics]") {
  // A dataset row: every canonical column lands in its field.
  const auto t = dataset("volumetrics_sp5.csv");
  const auto cols = io::specimen_columns(t);
  CHECK(cols.at("gmm") == t.column_index("gmm"));
  CHECK(cols.at("vtm_pct") == t.column_index("vtm_pct"));
  CHECK(cols.count("p0075_pct") == 0);
  const auto in = io::specimen_input(t, cols, 0);
  CHECK(*in.gmm == 2.431);
  CHECK(*in.gmb == 2.358);
  CHECK(*in.gb == 1.03);
  CHECK(*in.pb_pct == 6.9);
  CHECK(*in.gsb == 2.65);
  CHECK(*in.gse == 2.704);
  CHECK(*in.ps_pct == 93.1);
  CHECK(*in.pba_pct == 0.77);
  CHECK(*in.pbe_pct == 6.18);
  CHECK(*in.va_pct == 3.00);
  CHECK(*in.vma_pct == 17.16);
  CHECK(*in.vfa_pct == 82.50);
  CHECK_FALSE(in.p0075_pct);
  CHECK(in.name.empty());
  // Aliases in other cases; the first alias that is a column wins (VTM_pct before va),
  // text columns and empty cells read as absent, nmas and traffic are mapped too.
  const auto a = io::read_csv(
      "Specimen,GMM,Gmb,PB,Gsb,va,VTM_pct,P200,Ps,note,NMAS,esals_million\n"
      "A,2.5,2.4,5.0,2.65,9,4.0,4.5,95,x,12.5,10\n"
      "B,2.5,,5.0,2.65,9,4.0,4.5,95,y,12.5,10\n",
      "alias.csv");
  const auto ac = io::specimen_columns(a);
  CHECK(ac.at("gmm") == 1);
  CHECK(ac.at("pb_pct") == 3);
  CHECK(ac.at("vtm_pct") == 6);
  CHECK(ac.at("p0075_pct") == 7);
  CHECK(ac.at("nmas_mm") == 10);
  CHECK(ac.at("traffic_million_esals") == 11);
  CHECK(ac.count("gb") == 0);
  const auto ai = io::specimen_input(a, ac, 0);
  CHECK(*ai.gmm == 2.5);
  CHECK(*ai.pb_pct == 5.0);
  CHECK(*ai.va_pct == 4.0);
  CHECK(*ai.p0075_pct == 4.5);
  CHECK(*ai.ps_pct == 95.0);
  CHECK_FALSE(ai.gb);
  CHECK(io::specimen_cell(a, ac, "nmas_mm", 0) == 12.5);
  CHECK_FALSE(io::specimen_input(a, ac, 1).gmb);
  CHECK_FALSE(io::specimen_cell(a, io::SpecimenColumns{{"gmm", 9}}, "gmm", 0));  // the text column 'note'
}
