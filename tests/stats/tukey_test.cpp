#include <catch2/catch.hpp>

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/stats/anova.hpp"
#include "mix/stats/tukey.hpp"
#include "stats/nist_anova.hpp"

using namespace mix::stats;

TEST_CASE("Tukey with two groups equals the pooled two-sample t test", "[tukey]") {
  std::vector<double> y = {4.1, 5.3, 6.0, 5.5, 7.2, 8.9, 8.1, 7.7, 9.0};
  std::vector<std::uint32_t> g = {0, 0, 0, 0, 1, 1, 1, 1, 1};
  auto a = one_way_anova(y, g, {"A", "B"});
  auto r = tukey_hsd(a);
  REQUIRE(r.pairs.size() == 1);
  const auto& p = r.pairs[0];
  const double se_t = std::sqrt(a.ms_within * (1.0 / 4 + 1.0 / 5));
  const double t = (a.groups[0].mean - a.groups[1].mean) / se_t;
  boost::math::students_t_distribution<double> td(a.df_within);
  CHECK(p.diff == Approx(a.groups[1].mean - a.groups[0].mean).epsilon(1e-14));  // R's B-A
  CHECK(p.a == 1);
  CHECK(p.b == 0);
  CHECK(p.p_adj == Approx(2 * boost::math::cdf(boost::math::complement(td, std::fabs(t)))).epsilon(1e-9));
  // The simultaneous interval is the t interval: q_crit / sqrt(2) = t quantile.
  const double tq = boost::math::quantile(boost::math::complement(td, 0.025));
  CHECK(p.upr - p.diff == Approx(tq * se_t).epsilon(1e-8));
  CHECK(p.significant == (p.p_adj < 0.05));
}

TEST_CASE("Games-Howell with two groups equals Welch's t test", "[tukey][games-howell]") {
  std::vector<GroupSummary> g = {{"A", 5, 10.0, 1.0}, {"B", 8, 12.0, 3.0}};
  auto r = games_howell(g);
  const double va = 1.0 / 5, vb = 9.0 / 8;
  const double t = 2.0 / std::sqrt(va + vb);
  const double df = (va + vb) * (va + vb) / (va * va / 4 + vb * vb / 7);
  boost::math::students_t_distribution<double> td(df);
  CHECK(r.pairs[0].df == Approx(df).epsilon(1e-12));
  CHECK(r.pairs[0].p_adj == Approx(2 * boost::math::cdf(boost::math::complement(td, t))).epsilon(1e-9));
  CHECK(r.pairs[0].diff == 2.0);  // B-A, as R
}

TEST_CASE("Tukey-Kramer intervals and p-values agree at the boundary", "[tukey]") {
  // A pair whose |diff| equals q_crit * se has p_adj = alpha exactly.
  std::vector<GroupSummary> g = {{"A", 6, 0.0, 1.0}, {"B", 4, 0.0, 1.0}, {"C", 5, 0.0, 1.0}};
  const double mse = 1.0, df = 12;
  auto probe = tukey_hsd(g, mse, df, 0.05);
  const double se = std::sqrt(0.5 * mse * (1.0 / 6 + 1.0 / 4));
  g[0].mean = probe.q_crit * se;
  auto r = tukey_hsd(g, mse, df, 0.05);
  CHECK(r.pairs[0].p_adj == Approx(0.05).epsilon(1e-7));
  CHECK(r.pairs[0].upr == Approx(0.0).margin(1e-12));  // B-A = -q_crit se
  // Published critical value q(0.95; 3, 12) = 3.773 (studentized range tables).
  CHECK(probe.q_crit == Approx(3.773).margin(5e-4));
  CHECK(r.pairs.size() == 3);
  // R's order: B-A, C-A, C-B.
  CHECK(r.pairs[0].a == 1);
  CHECK(r.pairs[0].b == 0);
  CHECK(r.pairs[2].a == 2);
  CHECK(r.pairs[2].b == 1);
}

TEST_CASE("pairwise comparisons reject unusable input", "[tukey][errors]") {
  std::vector<GroupSummary> g = {{"A", 3, 1.0, 0.0}, {"B", 3, 2.0, 1.0}};
  CHECK_THROWS_AS(games_howell(g), mix::InputError);
  CHECK_THROWS_AS(tukey_hsd(g, 0.0, 4), mix::InputError);
  CHECK_THROWS_AS(tukey_hsd({{"A", 3, 1.0, 1.0}}, 1.0, 4), mix::InputError);
  CHECK_THROWS_AS(tukey_hsd(g, 1.0, 4, 0.0), mix::InputError);
}

TEST_CASE("Games-Howell does not overflow for SDs far from 1", "[tukey][games-howell]") {
  // va^2 in the Welch-Satterthwaite df overflowed for SD > 1e77 (and underflowed below 1e-77).
  const std::vector<GroupSummary> g = {{"A", 5, 10.0, 1.0}, {"B", 8, 12.0, 3.0}, {"C", 6, 11.0, 2.0}};
  const auto r0 = games_howell(g);
  for (double a : {1e150, 1e-150}) {
    std::vector<GroupSummary> s = g;
    for (auto& x : s) x.mean *= a, x.sd *= a;
    const auto r = games_howell(s);
    for (std::size_t i = 0; i < r.pairs.size(); ++i) {
      INFO("scale " << a << ", pair " << i);
      CHECK(r.pairs[i].df == Approx(r0.pairs[i].df).epsilon(1e-12));
      CHECK(r.pairs[i].p_adj == Approx(r0.pairs[i].p_adj).epsilon(1e-9));
      CHECK(r.pairs[i].se == Approx(r0.pairs[i].se * a).epsilon(1e-12));
    }
  }
  // A difference of means beyond double range is refused, not printed as inf.
  CHECK_THROWS_AS(games_howell({{"A", 5, 1.7e308, 1.0}, {"B", 5, -1.7e308, 1.0}}), mix::NumericalError);
}

namespace {

__extension__ typedef __int128 int128;

// Exact group sums of NIST data written as decimals: each value is an integer times
// 10^-k (k the most decimals in the file), summed in 128-bit integers.
struct ExactGroups {
  int k = 0;
  std::vector<std::string> names;  // in order of first appearance, as group_codes numbers them
  std::vector<std::int64_t> n;
  std::vector<int128> sum, sum_sq;  // of the integers
};

ExactGroups exact_groups(const NistAnova& ref) {
  ExactGroups e;
  for (const auto& v : ref.value_text) {
    auto dot = v.find('.');
    if (dot != std::string::npos) e.k = std::max(e.k, static_cast<int>(v.size() - dot - 1));
  }
  for (std::size_t i = 0; i < ref.value_text.size(); ++i) {
    const std::string& v = ref.value_text[i];
    REQUIRE(v.find_first_not_of("0123456789.-") == std::string::npos);
    auto dot = v.find('.');
    std::string digits = dot == std::string::npos ? v : v.substr(0, dot) + v.substr(dot + 1);
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(v.size() - dot - 1);
    const bool negative = !digits.empty() && digits[0] == '-';
    int128 m = 0;
    for (char ch : digits)
      if (ch != '-') m = m * 10 + (ch - '0');
    for (int d = decimals; d < e.k; ++d) m *= 10;
    if (negative) m = -m;
    auto it = std::find(e.names.begin(), e.names.end(), ref.group_text[i]);
    std::size_t g = static_cast<std::size_t>(it - e.names.begin());
    if (it == e.names.end()) {
      e.names.push_back(ref.group_text[i]);
      e.n.push_back(0);
      e.sum.push_back(0);
      e.sum_sq.push_back(0);
    }
    ++e.n[g];
    e.sum[g] += m;
    e.sum_sq[g] += m * m;
  }
  return e;
}

int128 gcd128(int128 a, int128 b) {
  if (a < 0) a = -a;
  while (b != 0) {
    int128 t = a % b;
    a = b;
    b = t;
  }
  return a;
}

// num / den as a double, reduced first (exact when both then fit in 53 bits).
double to_double(int128 num, int128 den) {
  const int128 g = gcd128(num, den);
  if (g > 1) num /= g, den /= g;
  return static_cast<double>(num) / static_cast<double>(den);
}

double pow10(int k) {
  double p = 1;
  for (int i = 0; i < k; ++i) p *= 10;
  return p;
}

}  // namespace

TEST_CASE("Tukey and Games-Howell differences and SEs on the 11 NIST ANOVA sets match exact arithmetic (LRE >= 12)",
          "[tukey][games-howell][nist]") {
  // Issue 20: differences came from uncentred means: on SmLs09 (1e12 + 0.x) 0.1 printed
  // as 0.0999755859375 (LRE 3.6). The means are now differenced on the reader's centring.
  const std::string dir = std::string(MIX_NIST_DIR) + "/anova/";
  for (const char* name : {"SiRstv", "SmLs01", "SmLs02", "SmLs03", "AtmWtAg", "SmLs04", "SmLs05", "SmLs06",
                           "SmLs07", "SmLs08", "SmLs09"}) {
    INFO(name);
    const auto ref = read_nist_anova(dir + name + ".dat", name);
    std::vector<std::size_t> rows(ref.data.rows());
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = i;
    const auto g = mix::io::group_codes(ref.data, 0, rows);
    const auto& y = ref.data.columns[1];
    const auto anova = one_way_anova(y.deviation, g.code, g.levels, 0.05, y.offset);
    const auto e = exact_groups(ref);
    REQUIRE(e.names == g.levels);
    const std::size_t k = e.names.size();
    // Exact within-group sums of squares: (n sum m^2 - (sum m)^2) / n / 10^(2k).
    std::vector<double> ss(k);
    double ss_within = 0;
    for (std::size_t i = 0; i < k; ++i) {
      ss[i] = to_double(e.n[i] * e.sum_sq[i] - e.sum[i] * e.sum[i], e.n[i]) / (pow10(e.k) * pow10(e.k));
      ss_within += ss[i];
    }
    const double df = static_cast<double>(ref.data.rows() - k);
    const double mse = ss_within / df;
    CHECK(lre(anova.ms_within, mse) >= 12);
    const auto tk = tukey_hsd(anova);
    const auto gh = games_howell(anova.groups);
    REQUIRE(tk.pairs.size() == k * (k - 1) / 2);
    double worst_diff = 15, worst_se = 15, worst_gh = 15;
    for (std::size_t p = 0; p < tk.pairs.size(); ++p) {
      const auto& c = tk.pairs[p];
      const std::size_t a = c.a, b = c.b;
      // mean_a - mean_b = (S_a n_b - S_b n_a) / (n_a n_b 10^k), one rounding to double.
      const double diff = to_double(e.sum[a] * e.n[b] - e.sum[b] * e.n[a], int128(e.n[a]) * e.n[b]) / pow10(e.k);
      const double se = std::sqrt(0.5 * mse * (1.0 / double(e.n[a]) + 1.0 / double(e.n[b])));
      const double va = ss[a] / double(e.n[a] - 1) / double(e.n[a]), vb = ss[b] / double(e.n[b] - 1) / double(e.n[b]);
      const double se_gh = std::sqrt(0.5 * (va + vb));
      worst_diff = std::min(worst_diff, lre(c.diff, diff));
      worst_se = std::min(worst_se, lre(c.se, se));
      worst_diff = std::min(worst_diff, lre(gh.pairs[p].diff, diff));
      worst_gh = std::min(worst_gh, lre(gh.pairs[p].se, se_gh));
      // The interval is centred on the exact difference.
      CHECK(lre(0.5 * (c.lwr + c.upr), diff) >= 12);
    }
    INFO("LRE: diff " << worst_diff << ", Tukey SE " << worst_se << ", Games-Howell SE " << worst_gh);
    CHECK(worst_diff >= 12);
    CHECK(worst_se >= 12);
    CHECK(worst_gh >= 12);
  }
}

TEST_CASE("the issue's example: {1e9+1e-5, 1e9+3e-5} vs {1e9+2e-5, 1e9+4e-5} differ by -1e-05", "[tukey]") {
  // B-A (R's sign) is +1e-05.
  auto t = mix::io::read_csv("g,y\nA,1000000000.00001\nA,1000000000.00003\nB,1000000000.00002\nB,1000000000.00004\n",
                             "close.csv");
  const auto g = mix::io::group_codes(t, 0, {0, 1, 2, 3});
  const auto& y = t.columns[1];
  const auto anova = one_way_anova(y.deviation, g.code, g.levels, 0.05, y.offset);
  CHECK(tukey_hsd(anova).pairs[0].diff == Approx(1e-05).epsilon(1e-12));  // was 1.00136e-05
  CHECK(games_howell(anova.groups).pairs[0].diff == Approx(1e-05).epsilon(1e-12));
  CHECK(tukey_hsd(anova).pairs[0].se == Approx(std::sqrt(0.5 * 2e-10 * 1.0)).epsilon(1e-12));
}

TEST_CASE("Welch and Brown-Forsythe give the same statistics on data shifted by 1e9 (12 digits)", "[anova][welch]") {
  // Issue 20: Welch's weighted mean was taken on uncentred means. Data and data + 1e9,
  // both read as decimals (the reader centres them exactly).
  const std::vector<std::pair<const char*, const char*>> data = {
      {"A", "12.345"}, {"A", "12.391"}, {"A", "12.302"}, {"A", "12.377"}, {"B", "12.512"}, {"B", "12.420"},
      {"B", "12.611"}, {"B", "12.455"}, {"B", "12.498"}, {"C", "12.150"}, {"C", "12.402"}, {"C", "12.271"}};
  std::string plain = "g,y\n", shifted = "g,y\n";
  for (const auto& [grp, v] : data) {
    plain += std::string(grp) + "," + v + "\n";
    shifted += std::string(grp) + ",10000000" + v + "\n";  // 1e9 + v: "1000000012.345"
  }
  auto stats = [](const std::string& csv) {
    auto t = mix::io::read_csv(csv, "w.csv");
    std::vector<std::size_t> rows(t.rows());
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = i;
    const auto g = mix::io::group_codes(t, 0, rows);
    const auto& y = t.columns[1];
    const auto anova = one_way_anova(y.deviation, g.code, g.levels, 0.05, y.offset);
    return std::pair{welch_anova(anova.groups), brown_forsythe(y.deviation, g.code, g.levels.size())};
  };
  REQUIRE(shifted.find("1000000012.345") != std::string::npos);
  const auto [w0, bf0] = stats(plain);
  const auto [w1, bf1] = stats(shifted);
  CHECK(lre(w1.f, w0.f) >= 12);
  CHECK(lre(w1.df2, w0.df2) >= 12);
  CHECK(lre(w1.p, w0.p) >= 12);
  CHECK(lre(bf1.f, bf0.f) >= 12);
  CHECK(lre(bf1.p, bf0.p) >= 12);
  // The summary route too: means read centred from a column of 1e9 + x.
  auto summary = [](const std::string& prefix) {
    auto t = mix::io::read_csv("g,mean\nA," + prefix + "12.3537\nB," + prefix + "12.4992\nC," + prefix + "12.2743\n",
                               "s.csv");
    std::vector<GroupSummary> gs;
    const std::size_t n[] = {4, 5, 3};
    const double sd[] = {0.0401, 0.0712, 0.1260};
    for (std::size_t r = 0; r < 3; ++r) {
      GroupSummary s;
      s.name = t.columns[0].text(r);
      s.n = n[r];
      s.mean = t.columns[1].value(r);
      s.offset = t.columns[1].offset;
      s.centred = t.columns[1].deviation[r];
      s.sd = sd[r];
      gs.push_back(s);
    }
    return std::tuple{welch_anova(gs), one_way_anova_summary(gs, SdType::sample), tukey_hsd(one_way_anova_summary(gs, SdType::sample))};
  };
  const auto [sw0, sa0, st0] = summary("");
  const auto [sw1, sa1, st1] = summary("10000000");
  CHECK(lre(sw1.f, sw0.f) >= 12);
  CHECK(lre(sa1.f, sa0.f) >= 12);
  CHECK(lre(sa1.ss_between, sa0.ss_between) >= 12);
  for (std::size_t p = 0; p < st0.pairs.size(); ++p) CHECK(lre(st1.pairs[p].diff, st0.pairs[p].diff) >= 12);
}
