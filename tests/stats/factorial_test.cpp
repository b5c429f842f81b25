// Two-way factorial ANOVA (Type I, II, III), residual diagnostics and simple-effects
// Tukey against R on tests/data/bbr_m_value_raw.csv (issue 21, item 1).
//
// The file holds illustrative replicates (3 per mix and temperature) drawn around
// the report's Table 5.15 m-value means and CVs for B34, A44, C44 and MnSP5 at 0, -12
// and -24 C: the report publishes only the summary rows, so these are NOT measured
// values. Made in R 4.2 by
//   set.seed(21); m <- read.csv("datasets/bbr_creep.csv"); m <- m[m$mix %in% c("B34","A44","C44","MnSP5"),]
//   for each row and r in 1:3: m_value_60s = round(rnorm(1, mean, mean * cv / 100), 3)
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/stats/factorial.hpp"
#include "mix/stats/normality.hpp"

using namespace mix::stats;

namespace {

struct Data {
  std::vector<double> y;
  std::vector<Factor> factors;
  double offset = 0;
};

// The file's rows, without the 1-based rows in `drop` (R's d[-drop, ]).
Data load(const std::vector<std::size_t>& drop = {}) {
  const auto t = mix::io::read_csv_file(std::string(MIX_SOURCE_DIR) + "/tests/data/bbr_m_value_raw.csv");
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (std::find(drop.begin(), drop.end(), r + 1) == drop.end()) rows.push_back(r);
  Data d;
  const auto& col = t.column("m_value_60s");
  d.offset = col.offset;
  for (auto r : rows) d.y.push_back(col.deviation[r]);
  for (const char* name : {"mix", "temperature_C"}) {
    auto g = mix::io::group_codes(t, t.column_index(name), rows);
    d.factors.push_back({name, g.levels, g.code});
  }
  return d;
}

const FactorialTerm& term(const FactorialAnova& a, const std::string& name) {
  for (const auto& t : a.terms)
    if (t.name == name) return t;
  FAIL("no term " << name);
  return a.terms.front();
}

struct Row {
  const char* name;
  double df, ss, f, p;
};

void check(const FactorialAnova& a, const std::vector<Row>& rows, double df_res, double ss_res) {
  CHECK(a.terms.size() == rows.size());
  for (const auto& r : rows) {
    const auto& t = term(a, r.name);
    INFO(r.name);
    CHECK(t.df == r.df);
    CHECK(t.ss == Approx(r.ss).epsilon(1e-12));
    CHECK(t.f == Approx(r.f).epsilon(1e-12));
    CHECK(t.p == Approx(r.p).epsilon(1e-9));
  }
  CHECK(a.df_residual == df_res);
  CHECK(a.ss_residual == Approx(ss_res).epsilon(1e-12));
}

}  // namespace

// R 4.2:
//   options(contrasts=c("contr.sum","contr.poly"), digits=15); library(car)
//   d <- read.csv("tests/data/bbr_m_value_raw.csv"); d$mix <- factor(d$mix)
//   d$temperature_C <- factor(d$temperature_C)
//   summary(aov(m_value_60s ~ mix * temperature_C, d))                  # Type I
//   l <- lm(m_value_60s ~ mix * temperature_C, d); Anova(l, type=2); Anova(l, type=3)
//   shapiro.test(residuals(l))
// (printed with format(x, digits=15)). Balanced: Type I = II = III for the effects.
//   mix                3 0.02406541666666664  19.39846846241685 1.32243823649452e-06
//   temperature_C      2 0.54933738888888883 664.20857123664928 9.75454230419421e-22
//   mix:temperature_C  6 0.00523950000000000   2.11170820178679 8.93058135258313e-02
//   Residuals         24 0.00992466666666667
//   Type III (Intercept) 1 1.83015802777778003 4425.71968831867161 9.79351840179052e-29
//   Shapiro-Wilk W = 0.976746243137955, p = 0.634914398890391
TEST_CASE("balanced two-way ANOVA as R's aov and car::Anova", "[factorial][R]") {
  const auto d = load();
  const std::vector<Row> effects = {{"mix", 3, 0.02406541666666664, 19.39846846241685, 1.32243823649452e-06},
                                    {"temperature_C", 2, 0.54933738888888883, 664.20857123664928, 9.75454230419421e-22},
                                    {"mix:temperature_C", 6, 0.00523950000000000, 2.11170820178679, 8.93058135258313e-02}};
  for (auto type : {SsType::type1, SsType::type2, SsType::type3}) {
    const auto a = factorial_anova(d.y, d.factors, {type, true, 0.05}, d.offset);
    CHECK(a.balanced);
    auto rows = effects;
    if (type == SsType::type3) rows.insert(rows.begin(), {"(Intercept)", 1, 1.83015802777778003, 4425.71968831867161, 9.79351840179052e-29});
    check(a, rows, 24, 0.00992466666666667);
    CHECK(a.terms.front().name == (type == SsType::type3 ? "(Intercept)" : "mix"));
    const auto sw = shapiro_wilk(a.residuals);
    CHECK(sw.w == Approx(0.976746243137955).epsilon(1e-12));
    CHECK(sw.p == Approx(0.634914398890391).epsilon(1e-10));
  }
  // Fitted values are the cell means on the data's scale.
  const auto a = factorial_anova(d.y, d.factors, {}, d.offset);
  CHECK(a.fitted[0] == Approx((0.351 + 0.339 + 0.396) / 3).epsilon(1e-14));
}

// R 4.2, as above on u <- d[-c(2, 5, 6, 14, 22, 30, 31), ] (29 rows; B34 at -12 C keeps
// a single observation):
// Type I   mix 3 0.01708182861247949 20.53467357862677 6.86129360445804e-06
//          temperature_C 2 0.49554919700141803 893.57596602454657 6.03245951373640e-18
//          mix:temperature_C 6 0.00607010657001045 3.64854547573374 1.63698547937591e-02
//          Residuals 17 0.00471383333333335
// Type II  mix 3 0.01942879104903717 23.35604057798897 2.91003254399951e-06
//          temperature_C 2 0.49554919700141781 893.57596602454623 6.03245951373640e-18
//          mix:temperature_C as Type I
// Type III (Intercept) 1 1.29632545959595880 4675.07679096232550 3.41389430384141e-22
//          mix 3 0.02151332801664355 25.86193658967856 1.45146867404903e-06
//          temperature_C 2 0.49267223714285668 888.38822240517709 6.33556191608663e-18
//          mix:temperature_C as Type I
// Shapiro-Wilk W = 0.971557841843041, p = 0.602652596210040
TEST_CASE("unbalanced two-way ANOVA: Type I, II and III differ as in R", "[factorial][R]") {
  const auto d = load({2, 5, 6, 14, 22, 30, 31});
  const Row inter = {"mix:temperature_C", 6, 0.00607010657001045, 3.64854547573374, 1.63698547937591e-02};
  const auto t1 = factorial_anova(d.y, d.factors, {SsType::type1, true, 0.05}, d.offset);
  CHECK_FALSE(t1.balanced);
  check(t1,
        {{"mix", 3, 0.01708182861247949, 20.53467357862677, 6.86129360445804e-06},
         {"temperature_C", 2, 0.49554919700141803, 893.57596602454657, 6.03245951373640e-18},
         inter},
        17, 0.00471383333333335);
  const auto t2 = factorial_anova(d.y, d.factors, {SsType::type2, true, 0.05}, d.offset);
  check(t2,
        {{"mix", 3, 0.01942879104903717, 23.35604057798897, 2.91003254399951e-06},
         {"temperature_C", 2, 0.49554919700141781, 893.57596602454623, 6.03245951373640e-18},
         inter},
        17, 0.00471383333333335);
  const auto t3 = factorial_anova(d.y, d.factors, {SsType::type3, true, 0.05}, d.offset);
  check(t3,
        {{"(Intercept)", 1, 1.29632545959595880, 4675.07679096232550, 3.41389430384141e-22},
         {"mix", 3, 0.02151332801664355, 25.86193658967856, 1.45146867404903e-06},
         {"temperature_C", 2, 0.49267223714285668, 888.38822240517709, 6.33556191608663e-18},
         inter},
        17, 0.00471383333333335);
  const auto sw = shapiro_wilk(t3.residuals);
  CHECK(sw.w == Approx(0.971557841843041).epsilon(1e-12));
  CHECK(sw.p == Approx(0.602652596210040).epsilon(1e-10));
}

// R 4.2 (emmeans' pairs(emmeans(l, ~ mix | temperature_C)) with Tukey adjustment, computed
// directly since emmeans is not installed):
//   mse <- deviance(l) / df.residual(l); df <- df.residual(l); at temperature t:
//   m <- tapply(y, mix, mean); n <- tapply(y, mix, length); se <- sqrt(mse/2*(1/n[a]+1/n[b]))
//   diff = m[a] - m[b]; p = ptukey(abs(diff)/se, 4, df, lower.tail=FALSE); qtukey(0.95, 4, df)
// balanced, mse 0.000413527777777777 on 24 df, q 3.9012619597785760:
//   0 C:   B34-C44 -0.0386666666666667 0.1194448388546127; B34-MnSP5 -0.073666666666666658 0.000937829659131695
//          A44-C44 -0.0510000000000000 0.0251399665248156; A44-MnSP5 -0.08599999999999997 0.00014633367668504
//   -24 C: B34-C44 -0.0296666666666667 0.3039292819414600; B34-MnSP5 -0.0463333333333333 0.0466987185430705
//          A44-C44 -0.00133333333333333 0.99980878303535947; A44-MnSP5 -0.018 0.702338419046067
// unbalanced, mse 0.000277284313725491 on 17 df, q 4.0199847490120950:
//   0 C:   B34-C44 -0.0271666666666667 0.3129556085477725; B34-MnSP5 -0.061 0.00941632742124476
//          A44-C44 -0.05099999999999999 0.00783775310330626; A44-MnSP5 -0.084833333333333316 0.000177383069251302
TEST_CASE("simple-effects Tukey within each temperature on the full model's MSE", "[factorial][tukey][R]") {
  struct Pair {
    std::size_t a, b;
    double diff, p;
  };
  auto run = [](const Data& d, const std::string& level, double mse, double df, double q,
                const std::vector<Pair>& pairs) {
    const auto model = factorial_anova(d.y, d.factors, {}, d.offset);
    CHECK(model.ms_residual == Approx(mse).epsilon(1e-12));
    const auto se = simple_effects_tukey(d.y, d.factors, 0, 1, model, d.offset);
    REQUIRE(se.size() == 3);
    const SimpleEffect* e = nullptr;
    for (const auto& s : se)
      if (s.at_level == level) e = &s;
    REQUIRE(e != nullptr);
    CHECK(e->at_factor == "temperature_C");
    CHECK(e->of_factor == "mix");
    CHECK(e->tukey.df_error == df);
    CHECK(e->tukey.q_crit == Approx(q).epsilon(1e-6));  // R's qtukey iterates to eps = 1e-4
    for (const auto& p : pairs) {
      const PairComparison* c = nullptr;
      // emmeans' a - b; mixtool's pairs are TukeyHSD's (later minus earlier): (b, a), -diff.
      for (const auto& x : e->tukey.pairs)
        if (x.a == p.b && x.b == p.a) c = &x;
      REQUIRE(c != nullptr);
      CHECK(c->diff == Approx(-p.diff).epsilon(1e-12));
      CHECK(c->p_adj == Approx(p.p).epsilon(1e-6));
    }
  };
  // Levels by first appearance: B34 0, A44 1, C44 2, MnSP5 3.
  const auto d = load();
  run(d, "0", 0.000413527777777777, 24, 3.9012619597785760,
      {{0, 2, -0.0386666666666667, 0.1194448388546127}, {0, 3, -0.073666666666666658, 0.000937829659131695},
       {1, 2, -0.0510000000000000, 0.0251399665248156}, {1, 3, -0.08599999999999997, 0.00014633367668504}});
  run(d, "-24", 0.000413527777777777, 24, 3.9012619597785760,
      {{0, 2, -0.0296666666666667, 0.3039292819414600}, {0, 3, -0.0463333333333333, 0.0466987185430705},
       {1, 2, -0.00133333333333333, 0.99980878303535947}, {1, 3, -0.018, 0.702338419046067}});
  run(load({2, 5, 6, 14, 22, 30, 31}), "0", 0.000277284313725491, 17, 4.0199847490120950,
      {{0, 2, -0.0271666666666667, 0.3129556085477725}, {0, 3, -0.061, 0.00941632742124476},
       {1, 2, -0.05099999999999999, 0.00783775310330626}, {1, 3, -0.084833333333333316, 0.000177383069251302}});
}

TEST_CASE("factorial ANOVA refuses what it cannot fit", "[factorial][errors]") {
  const auto d = load();
  CHECK_THROWS_WITH(factorial_anova(d.y, {d.factors[0]}), Catch::Contains("at least 2 factors"));
  // One observation per cell: no residual df for the full model; the additive model fits.
  std::vector<double> y = {1, 2, 4, 3, 5, 9};
  std::vector<Factor> f = {{"a", {"x", "y"}, {0, 0, 0, 1, 1, 1}}, {"b", {"p", "q", "r"}, {0, 1, 2, 0, 1, 2}}};
  CHECK_THROWS_WITH(factorial_anova(y, f), Catch::Contains("no residual degrees of freedom"));
  // R: summary(aov(y ~ a + b)) with y = c(1,2,4,3,5,9): a 1 SS 16.6666666666667, b 2 SS 20.99999999999999, Residuals 2 SS 2.33333333333333
  const auto add = factorial_anova(y, f, {SsType::type1, false, 0.05});
  REQUIRE(add.terms.size() == 2);
  CHECK(add.terms[0].ss == Approx(16.6666666666667).epsilon(1e-12));
  CHECK(add.terms[1].ss == Approx(21).epsilon(1e-12));
  CHECK(add.ss_residual == Approx(2.33333333333333).epsilon(1e-12));
  // An empty cell: Type III is refused (aliased), Type I works.
  std::vector<double> y2 = {1, 2, 4, 3, 5, 9, 6, 2};
  std::vector<Factor> f2 = {{"a", {"x", "y"}, {0, 0, 0, 1, 1, 0, 0, 1}}, {"b", {"p", "q", "r"}, {0, 1, 2, 0, 1, 0, 1, 0}}};
  CHECK_THROWS_WITH(factorial_anova(y2, f2, {SsType::type3, true, 0.05}), Catch::Contains("empty cell"));
  CHECK_NOTHROW(factorial_anova(y2, f2, {SsType::type1, true, 0.05}));
}

// Three factors: a third, unbalanced factor lab = rep(c("L1","L2","L1"), 12) over the
// 36 rows (cells of 1 or 2 observations). R 4.2, contrasts as above:
//   d$lab <- factor(rep(c("L1","L2","L1"), 12)); l <- lm(m_value_60s ~ mix*temperature_C*lab, d)
//   summary(aov(...))[[1]][["Sum Sq"]]; Anova(l, type=2); Anova(l, type=3)
// Type I  SS 2.40654166666666e-02 5.49337388888889e-01 3.55555555555537e-06 5.23950000000000e-03
//            5.73666666666663e-04 1.55477777777779e-03 2.36766666666668e-03; Residuals 5.42499999999999e-03 on 12 df
// Type II p  1.04296173818444e-04 8.74493120632362e-13 9.30796049113869e-01 1.56245070687466e-01
//            7.39989184093183e-01 2.20469684440427e-01 5.42043827574619e-01
// Type III SS (Intercept) 1.62841088888889 mix 2.24672222222222e-02 temperature_C 4.75957444444444e-01
//            lab 3.55555555555526e-06 mix:temperature_C 5.19744444444445e-03 (others as Type I)
//          p  3.02746277980578e-16 1.44913188602252e-04 2.04859905277439e-12 9.30796049113869e-01
//             1.59043245978219e-01 7.39989184093184e-01 2.20469684440427e-01 5.42043827574619e-01
TEST_CASE("three-way unbalanced ANOVA as R", "[factorial][R]") {
  auto d = load();
  Factor lab{"lab", {"L1", "L2"}, {}};
  for (std::size_t i = 0; i < d.y.size(); ++i) lab.code.push_back(i % 3 == 1 ? 1 : 0);
  d.factors.push_back(lab);
  const char* names[] = {"mix", "temperature_C", "lab", "mix:temperature_C", "mix:lab", "temperature_C:lab",
                         "mix:temperature_C:lab"};
  const double df[] = {3, 2, 1, 6, 3, 2, 6};
  const double ss1[] = {2.40654166666666e-02, 5.49337388888889e-01, 3.55555555555537e-06, 5.23950000000000e-03,
                        5.73666666666663e-04, 1.55477777777779e-03, 2.36766666666668e-03};
  const double p2[] = {1.04296173818444e-04, 8.74493120632362e-13, 9.30796049113869e-01, 1.56245070687466e-01,
                       7.39989184093183e-01, 2.20469684440427e-01, 5.42043827574619e-01};
  const double ss3[] = {2.24672222222222e-02, 4.75957444444444e-01, 3.55555555555526e-06, 5.19744444444445e-03,
                        5.73666666666662e-04, 1.55477777777779e-03, 2.36766666666668e-03};
  const double p3[] = {1.44913188602252e-04, 2.04859905277439e-12, 9.30796049113869e-01, 1.59043245978219e-01,
                       7.39989184093184e-01, 2.20469684440427e-01, 5.42043827574619e-01};
  const auto t1 = factorial_anova(d.y, d.factors, {SsType::type1, true, 0.05}, d.offset);
  const auto t2 = factorial_anova(d.y, d.factors, {SsType::type2, true, 0.05}, d.offset);
  const auto t3 = factorial_anova(d.y, d.factors, {SsType::type3, true, 0.05}, d.offset);
  CHECK_FALSE(t1.balanced);
  for (const auto* a : {&t1, &t2, &t3}) {
    CHECK(a->df_residual == 12);
    CHECK(a->ss_residual == Approx(5.42499999999999e-03).epsilon(1e-11));
  }
  REQUIRE(t3.terms.size() == 8);
  CHECK(t3.terms[0].ss == Approx(1.62841088888889).epsilon(1e-12));
  CHECK(t3.terms[0].p == Approx(3.02746277980578e-16).epsilon(1e-8));
  for (int i = 0; i < 7; ++i) {
    INFO(names[i]);
    CHECK(t1.terms[i].name == names[i]);
    CHECK(t1.terms[i].df == df[i]);
    // lab's SS (3.6e-6 of a total near 0.6) is a difference of nearly equal RSS: 1e-9 relative.
    CHECK(t1.terms[i].ss == Approx(ss1[i]).epsilon(i == 2 ? 1e-9 : 1e-11));
    CHECK(t2.terms[i].p == Approx(p2[i]).epsilon(1e-8));
    CHECK(t3.terms[i + 1].ss == Approx(ss3[i]).epsilon(i == 2 ? 1e-9 : 1e-11));
    CHECK(t3.terms[i + 1].p == Approx(p3[i]).epsilon(1e-8));
  }
}
