// Volumetrics, a one-way ANOVA with Tukey letters and a master-curve fit through
// the installed libmix. Prints "name value" lines (checked by tests/install/consumer_check.sh).
#include <mix/mastercurve.hpp>
#include <mix/stats/anova.hpp>
#include <mix/stats/cld.hpp>
#include <mix/stats/tukey.hpp>
#include <mix/volumetrics.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

void print(const std::string& name, double value) { std::printf("%s %.9g\n", name.c_str(), value); }

void volumetrics() {
  mix::volumetrics::SpecimenInput in;
  in.name = "hand";
  in.gmm = 2.500;
  in.gmb = 2.400;
  in.pb_pct = 5.0;
  in.gb = 1.030;
  in.gsb = 2.650;
  in.p0075_pct = 4.5;
  const auto v = mix::volumetrics::analyse(in);
  print("volumetrics.va_pct", v.va_pct.value);
  print("volumetrics.vma_pct", v.vma_pct.value);
  print("volumetrics.vfa_pct", v.vfa_pct.value);
  print("volumetrics.percent_gmm", v.percent_gmm.value);
  print("volumetrics.gse", v.gse.value);
  print("volumetrics.pba_pct", v.pba_pct.value);
  print("volumetrics.pbe_pct", v.pbe_pct.value);
  print("volumetrics.dust_proportion", v.dust_proportion.value);
}

void anova() {
  const std::vector<std::string> names{"A", "B", "C"};
  const std::vector<double> values{1, 2, 3, 3, 4, 5, 5, 6, 7};
  const std::vector<std::uint32_t> group{0, 0, 0, 1, 1, 1, 2, 2, 2};
  const auto t = mix::stats::one_way_anova(values, group, names);
  print("anova.ss_between", t.ss_between);
  print("anova.ss_within", t.ss_within);
  print("anova.df_between", t.df_between);
  print("anova.df_within", t.df_within);
  print("anova.f", t.f);
  print("anova.p", t.p);
  print("anova.f_crit", t.f_crit);

  const auto hsd = mix::stats::tukey_hsd(t);
  print("tukey.q_crit", hsd.q_crit);
  const std::size_t k = names.size();
  std::vector<std::vector<bool>> different(k, std::vector<bool>(k, false));
  for (const auto& pair : hsd.pairs) {
    const std::string key = "tukey." + names[pair.a] + "-" + names[pair.b];
    print(key + ".diff", pair.diff);
    print(key + ".q", pair.q);
    print(key + ".significant", pair.significant ? 1 : 0);
    different[pair.a][pair.b] = different[pair.b][pair.a] = pair.significant;
  }
  std::vector<double> means;
  for (const auto& g : hsd.groups) means.push_back(g.mean);
  const auto letters = mix::stats::compact_letter_display(different, means);
  for (std::size_t g = 0; g < k; ++g) std::printf("letters.%s %s\n", names[g].c_str(), letters.letters[g].c_str());
}

void mastercurve() {
  // Exact data from a sigmoid with a polynomial shift (Tref = 20 °C), all in log10 GPa:
  // log|E*| = delta + alpha / (1 + exp(beta + gamma log f_r)), log a_T = a1 (T - 20) + a2 (T - 20)^2.
  const double delta = -1.0, alpha = 2.5, beta = -0.5, gamma = -0.6, a1 = -0.12, a2 = 0.0006;
  std::vector<mix::mastercurve::Point> points;
  for (double t : {-10.0, 4.0, 20.0, 37.0})
    for (double f : {0.1, 0.5, 1.0, 5.0, 10.0, 25.0}) {
      const double log_at = a1 * (t - 20) + a2 * (t - 20) * (t - 20);
      const double log_e = delta + alpha / (1 + std::exp(beta + gamma * (std::log10(f) + log_at)));
      points.push_back({t, f, std::pow(10.0, log_e)});
    }
  mix::mastercurve::Options options;
  options.tref_C = 20.0;
  const auto fit = mix::mastercurve::fit_master_curve(points, options, "synthetic");
  for (const auto& p : fit.parameters) print("mastercurve." + p.name, p.value);
  print("mastercurve.ssr", fit.ssr);
  print("mastercurve.estar_GPa_20C_10Hz", mix::mastercurve::predict(fit.curve, 20.0, 10.0).modulus);
  print("mastercurve.estar_GPa_4C_10Hz", mix::mastercurve::predict(fit.curve, 4.0, 10.0).modulus);
}

}  // namespace

int main() {
  try {
    volumetrics();
    anova();
    mastercurve();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
