// The tables, JSON and figures of a mix design (mix/report/design.hpp) on a hand-made
// result: what each row says for a candidate that meets every criterion, one that fails
// one and is tied, and one that never reaches the target air voids.
#include <catch2/catch.hpp>

#include "mix/report/design.hpp"

namespace ds = mix::design;

namespace {

ds::Request request() {
  ds::Request r;
  r.stockpiles = {{"coarse", {12.5, 4.75, 0.075}, {95, 30, 1}}, {"fine", {12.5, 4.75, 0.075}, {100, 90, 8}}};
  r.gsb = {2.70, 2.65};
  r.gb = 1.03;
  r.gse = 2.75;
  r.pb_levels_pct = {5, 6};
  r.specimens = 2;
  r.dem.particles = 30;
  r.seed = 3;
  return r;
}

ds::CandidateResult candidate(const std::string& name, const std::string& origin, double mdl, int rank) {
  ds::CandidateResult c;
  c.candidate.name = name;
  c.candidate.origin = origin;
  c.candidate.proportions_pct = {60, 40};
  c.candidate.combined = {name, {12.5, 4.75, 0.075}, {97, 54, 3.8}};
  c.candidate.gsb = 2.68;
  c.candidate.mdl_deviation_pct = mdl;
  c.candidate.p0075_pct = 3.8;
  c.rank = rank;
  for (double pb : {5.0, 6.0}) {
    ds::Level l;
    l.pb_pct = pb;
    l.va_pct = 10 - pb;
    l.curve = {80, 85, 88};
    c.levels.push_back(l);
  }
  return c;
}

ds::Optimum optimum(double pb, bool vfa_pass) {
  ds::Optimum o;
  o.pb_pct = pb;
  o.pb_se = 0.13;
  o.gmm = 2.5;
  o.vma_pct = 14.5;
  o.vfa_pct = vfa_pass ? 72.4 : 80.2;
  o.pbe_pct = 4.75;
  o.dust_proportion = 0.8;
  o.checks = {{"VMA %", 14.5, 14.0, std::nullopt, true}, {"VFA %", o.vfa_pct, 65.0, 75.0, vfa_pass}};
  o.passes = vfa_pass;
  return o;
}

}  // namespace

TEST_CASE("design document: ranking, criteria, ties and the candidate without an optimum", "[report][design]") {
  const auto r = request();
  ds::Result res;
  res.plan.gse = 2.75;
  res.plan.nmas_mm = 12.5;
  res.plan.pb_levels_pct = {5, 6};
  res.plan.levels.ninitial = 7;
  res.plan.levels.ndesign = 75;
  res.plan.levels.nmax = 115;
  res.plan.levels.table = "AASHTO R 35";
  res.plan.limits = {{12.5, 90.0, 100.0}, {0.075, 2.0, 10.0}};
  res.tasks = 12;
  res.candidates = {candidate("C1", "optimised", -2.5, 1), candidate("C2", "finest", 3.25, 2),
                    candidate("C3", "coarsest", -6, 3)};
  res.candidates[0].optimum = optimum(5.25, true);
  res.candidates[1].optimum = optimum(5.375, false);
  res.candidates[1].tied_with = {"C1"};
  res.candidates[0].tied_with = {"C2"};
  res.candidates[2].note = "Va 5.1-6.3 % over Pb 5-6 %";
  mix::report::DesignRunInfo info{"piles.csv", 8, 4, 1, 2};
  const auto doc = mix::report::design_document(r, res, info);

  REQUIRE(doc.preamble.size() == 2);
  CHECK(doc.preamble[0] ==
        "mixtool design: piles.csv (2 stockpiles), 3 candidates x 2 Pb levels x 2 specimen(s) = 12 DEM tasks (8 run now, "
        "4 from the state file; 2 concurrent x 1 thread(s))");
  CHECK(doc.preamble[1].find("Gse 2.750, Gb 1.03; Ninitial 7, Ndesign 75, Nmax 115 (AASHTO R 35); target 4 % air voids") == 0);
  CHECK(doc.preamble[1].find("DEM 30 particles, seeds 3..4") != std::string::npos);
  REQUIRE(doc.tables.size() == 4);
  const auto& rank = doc.tables[0];
  CHECK(rank.id == "design_ranking");
  REQUIRE(rank.rows.size() == 3);
  CHECK(rank.rows[0][1].text == "C1");
  CHECK(rank.rows[0][3].text == "coarse");  // below the maximum density line
  CHECK(rank.rows[1][3].text == "fine");
  CHECK(rank.rows[0][4].text == "5.25");
  CHECK(rank.rows[1][4].text == "5.38");  // 2 decimals; the CSV keeps 5.375
  CHECK(*rank.rows[1][4].number == 5.375);
  CHECK(rank.rows[0][5].text == "0.13");
  CHECK(rank.rows[0][13].text == "all pass");
  CHECK(rank.rows[1][13].text == "fails: VFA %");
  CHECK(rank.rows[1][14].text == "C1");
  for (std::size_t k = 4; k <= 12; ++k) CHECK(rank.rows[2][k].is_missing);
  CHECK(rank.rows[2][13].text == "target Va not reached");
  CHECK(rank.notes.at(0) == "C3: Va 5.1-6.3 % over Pb 5-6 %");
  CHECK(rank.notes.at(1).rfind("Pb SE: SD of the mean Va", 0) == 0);  // two specimens: the noise is judged
  const auto& cands = doc.tables[1];
  CHECK(cands.header == std::vector<std::string>{"Candidate", "Origin", "coarse %", "fine %", "Gsb", "Mean P - P_MDL %", "CA",
                                                  "FAc", "FAf", "P0.075 %"});
  CHECK(cands.rows[0][4].text == "2.680");
  CHECK(cands.rows[0][6].is_missing);  // no Bailey ratios given
  CHECK(doc.tables[2].rows.size() == 6);   // 3 candidates x 2 levels
  CHECK(doc.tables[3].rows.size() == 4);   // the checks of the two optima
  CHECK(doc.tables[3].rows[3][5].text == "no");
  CHECK(doc.json["candidates"][2]["optimum"].is_null());
  CHECK(doc.json["candidates"][2]["note"] == "Va 5.1-6.3 % over Pb 5-6 %");
  CHECK(doc.json["candidates"][1]["optimum"]["pb_pct"] == 5.375);
  CHECK(doc.json["tasks_run"] == 8);
  CHECK(doc.json["tasks_from_state"] == 4);

  const auto figs = mix::report::design_figures(r, res);
  REQUIRE(figs.size() == 3);
  CHECK(figs[0].name == "design_gradations");
  CHECK(figs[0].figure.series.size() == 5);  // the maximum density line, the limits, 3 candidates
  CHECK(figs[0].figure.series[1].y_low == std::vector<double>{90, 2});
  CHECK(figs[1].name == "design_pb_va");
  CHECK(figs[1].figure.series.size() == 3);
  CHECK(figs[1].figure.series[0].y == std::vector<double>{5, 4});
  CHECK(figs[2].name == "design_curves");
  CHECK(figs[2].figure.series.size() == 6);

  // one specimen: no spread, so no ties judged (said under the table)
  auto one = r;
  one.specimens = 1;
  CHECK(mix::report::design_document(one, res, info).tables[0].notes.at(1).rfind("One specimen per Pb", 0) == 0);
}
