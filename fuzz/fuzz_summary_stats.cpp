// Fuzz target: one-way ANOVA, Welch, Tukey-Kramer and Games-Howell from summary rows
// (mix::stats::one_way_anova_summary, welch_anova, tukey_hsd, games_howell). Input:
// text lines "name,n,mean,sd" ('#' lines skipped); the first line may be
// "options,<sd type: sample|population>,<alpha>". Numbers are read with
// std::from_chars (so "inf", "nan", "1e308", "-0" reach the library as written); a
// line whose n is not an unsigned integer is skipped. Errors must be mix::Error; a
// result returned must be a result: p-values in [0, 1], intervals ordered and
// around the difference, no NaN.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "mix/error.hpp"
#include "mix/stats/anova.hpp"
#include "mix/stats/tukey.hpp"

namespace ms = mix::stats;

namespace {

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_summary_stats: %s\n", what);
  std::abort();
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  for (;;) {
    const auto k = s.find(sep);
    out.push_back(s.substr(0, k));
    if (k == std::string_view::npos) return out;
    s.remove_prefix(k + 1);
  }
}

bool to_double(std::string_view s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

void check_p(double p, const char* what) {
  if (!(p >= 0 && p <= 1)) broken(what);
}

void check_pairs(const ms::PairwiseResult& r, std::size_t k) {
  if (r.pairs.size() != k * (k - 1) / 2) broken("pair count");
  for (const auto& c : r.pairs) {
    if (c.a >= k || c.b >= k || c.a <= c.b) broken("pair indices");  // a > b: R's "B-A"
    check_p(c.p_adj, "pairwise p_adj outside [0, 1]");
    if (std::isnan(c.diff) || std::isnan(c.se) || std::isnan(c.q)) broken("pairwise NaN diff/se/q");
    if (!(c.lwr <= c.upr)) broken("pairwise interval not ordered");
    if (std::isfinite(c.diff) && std::isfinite(c.lwr) && std::isfinite(c.upr) && !(c.lwr <= c.diff && c.diff <= c.upr))
      broken("pairwise interval does not hold the difference");
    if (c.significant != (c.p_adj < r.alpha)) broken("significant != (p_adj < alpha)");
  }
}

template <class F>
void guarded(F&& f) {
  try {
    f();
  } catch (const mix::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ms::SdType sd_type = ms::SdType::sample;
  double alpha = 0.05;
  std::vector<ms::GroupSummary> groups;
  for (auto line : split(text, '\n')) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#') continue;
    const auto f = split(line, ',');
    if (f.size() >= 3 && f[0] == "options") {
      sd_type = f[1] == "population" ? ms::SdType::population : ms::SdType::sample;
      if (!to_double(f[2], alpha)) alpha = 0.05;
      continue;
    }
    if (f.size() < 4 || groups.size() >= 16) continue;
    ms::GroupSummary g;
    g.name = std::string(f[0]);
    const auto r = std::from_chars(f[1].data(), f[1].data() + f[1].size(), g.n);
    if (r.ec != std::errc() || r.ptr != f[1].data() + f[1].size()) continue;
    if (!to_double(f[2], g.mean) || !to_double(f[3], g.sd)) continue;
    groups.push_back(g);
  }
  const std::size_t k = groups.size();
  guarded([&] {
    const auto a = ms::one_way_anova_summary(groups, sd_type, alpha);
    check_p(a.p, "ANOVA p outside [0, 1]");
    if (std::isnan(a.f) || std::isnan(a.ss_between) || std::isnan(a.ss_within) || std::isnan(a.f_crit))
      broken("ANOVA NaN");
    if (a.ss_between < 0 || a.ss_within < 0) broken("negative sum of squares");
    guarded([&] { check_pairs(ms::tukey_hsd(a), k); });
  });
  guarded([&] {
    const auto w = ms::welch_anova(groups);
    check_p(w.p, "Welch p outside [0, 1]");
    if (std::isnan(w.f) || std::isnan(w.df2)) broken("Welch NaN");
  });
  guarded([&] { check_pairs(ms::games_howell(groups, alpha), k); });
  return 0;
}
