#include "mix/gradation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <cmath>
#include <numeric>
#include <optional>
#include <utility>

#include "mix/error.hpp"

namespace mix::gradation {

bool same_sieve(double a_mm, double b_mm) { return std::abs(a_mm - b_mm) <= 1e-6 * std::max(1.0, std::max(a_mm, b_mm)); }

namespace {

// Superpave sieve series (M 323): the steps NMAS and maximum size move along.
const double kSuperpaveSeries[] = {63.0, 50.0, 37.5, 25.0, 19.0, 12.5, 9.5, 4.75,
                                   2.36, 1.18, 0.6,  0.3,  0.15, 0.075};
// Sieves the Bailey method picks its control sieves from (Vavrik et al. 2002 use
// the 6.25 mm sieve as the half sieve of 12.5 mm mixtures).
const double kBaileySeries[] = {50.0, 37.5, 25.0, 19.0, 12.5, 9.5, 6.3, 4.75,
                                2.36, 1.18, 0.6,  0.3,  0.15, 0.075};

std::string lower_trim(std::string_view s) {
  std::string out;
  for (char c : s) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  auto b = out.find_first_not_of(" \t"), e = out.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : out.substr(b, e - b + 1);
}

std::optional<double> to_number(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

// "3/4", "1-1/2", "1 1/2", "1.5", "2" -> inches.
std::optional<double> parse_inches(std::string_view s) {
  auto slash = s.find('/');
  if (slash == std::string_view::npos) return to_number(s);
  std::string_view whole;
  std::string_view frac = s;
  auto sep = s.find_first_of("- ");
  if (sep != std::string_view::npos && sep < slash) {
    whole = s.substr(0, sep);
    frac = s.substr(sep + 1);
    slash = frac.find('/');
  }
  auto num = to_number(frac.substr(0, slash)), den = to_number(frac.substr(slash + 1));
  if (!num || !den || *den <= 0.0) return std::nullopt;
  double w = 0.0;
  if (!whole.empty()) {
    auto wv = to_number(whole);
    if (!wv) return std::nullopt;
    w = *wv;
  }
  return w + *num / *den;
}

std::string describe(double size_mm) {
  for (const auto& s : standard_sieves())
    if (same_sieve(s.size_mm, size_mm)) return fmt::format("{} mm ({})", s.size_mm, s.name);
  return fmt::format("{} mm", size_mm);
}

}  // namespace

const std::vector<StandardSieve>& standard_sieves() {
  static const std::vector<StandardSieve> sieves = {
      {75.0, "3\""},   {63.0, "2-1/2\""}, {50.0, "2\""},  {37.5, "1-1/2\""}, {25.0, "1\""},
      {19.0, "3/4\""}, {12.5, "1/2\""},   {9.5, "3/8\""}, {6.3, "1/4\""},    {4.75, "#4"},
      {2.36, "#8"},    {2.0, "#10"},      {1.18, "#16"},  {0.85, "#20"},     {0.6, "#30"},
      {0.425, "#40"},  {0.3, "#50"},      {0.18, "#80"},  {0.15, "#100"},    {0.075, "#200"}};
  return sieves;
}

double parse_sieve(std::string_view text) {
  const std::string s = lower_trim(text);
  auto bad = [&]() {
    return InputError(fmt::format("'{}' is not a sieve (give the opening in mm, e.g. 4.75, or a US designation "
                                  "such as 3/4\", 1/2in, #4, No. 200)",
                                  text));
  };
  if (s.empty()) throw bad();
  // Mesh numbers: "#4", "no. 4", "no.4", "no 4".
  std::string_view rest;
  if (s[0] == '#') rest = std::string_view(s).substr(1);
  else if (s.rfind("no.", 0) == 0) rest = std::string_view(s).substr(3);
  else if (s.rfind("no ", 0) == 0) rest = std::string_view(s).substr(3);
  if (!rest.empty()) {
    auto n = to_number(rest);
    if (!n) throw bad();
    for (const auto& sv : standard_sieves())
      if (sv.name[0] == '#' && std::abs(std::atof(sv.name + 1) - *n) < 1e-9) return sv.size_mm;
    throw InputError(fmt::format("'{}': no standard sieve has mesh number {}", text, *n));
  }
  // Inches: 3/4", 3/4in, 3/4 inch.
  std::string_view sv(s);
  bool inches = false;
  for (std::string_view suffix : {std::string_view("\""), std::string_view("inch"), std::string_view("in")}) {
    if (sv.size() > suffix.size() && sv.substr(sv.size() - suffix.size()) == suffix) {
      sv.remove_suffix(suffix.size());
      inches = true;
      break;
    }
  }
  if (inches) {
    auto in = parse_inches(sv);
    if (!in) throw bad();
    for (const auto& st : standard_sieves()) {
      if (st.name[0] == '#') continue;
      auto v = parse_inches(std::string_view(st.name, std::strlen(st.name) - 1));
      if (v && std::abs(*v - *in) < 1e-9) return st.size_mm;
    }
    throw InputError(fmt::format("'{}': {} in is not a standard sieve", text, *in));
  }
  double scale = 1.0;
  for (auto [suffix, f] : {std::pair{std::string_view("mm"), 1.0}, std::pair{std::string_view("\xc2\xb5m"), 1e-3},
                           std::pair{std::string_view("um"), 1e-3}}) {
    if (sv.size() > suffix.size() && sv.substr(sv.size() - suffix.size()) == suffix) {
      sv.remove_suffix(suffix.size());
      scale = f;
      break;
    }
  }
  auto v = to_number(sv);
  if (!v || !(*v > 0.0) || !std::isfinite(*v)) throw bad();
  return *v * scale;
}

std::string sieve_label(double size_mm) {
  for (const auto& s : standard_sieves())
    if (same_sieve(s.size_mm, size_mm)) return s.name;
  return fmt::format("{} mm", size_mm);
}

std::optional<std::string> nothing_passes(const std::vector<double>& passing) {
  if (passing.empty() || !std::all_of(passing.begin(), passing.end(), [](double p) { return p == 0.0; }))
    return std::nullopt;
  return std::string("0 % passes every sieve: there is no material to grade (is this % retained, or an empty "
                     "record?)");
}

std::vector<GradationProblem> check_gradation(const std::vector<double>& size_mm,
                                              const std::vector<double>& passing, double tolerance) {
  std::vector<GradationProblem> out;
  if (size_mm.size() != passing.size()) {
    out.push_back({0, fmt::format("{} sieve sizes but {} % passing values", size_mm.size(), passing.size())});
    return out;
  }
  if (size_mm.empty()) {
    out.push_back({0, "no sieves"});
    return out;
  }
  for (std::size_t i = 0; i < size_mm.size(); ++i) {
    if (!std::isfinite(size_mm[i]) || size_mm[i] <= 0.0)
      out.push_back({i, fmt::format("sieve size {} mm is not a positive number", size_mm[i])});
    else if (!std::isfinite(passing[i]) || passing[i] < 0.0 || passing[i] > 100.0)
      out.push_back({i, fmt::format("{} % passing the {} sieve is outside 0-100 %", passing[i],
                                    describe(size_mm[i]))});
  }
  if (!out.empty()) return out;
  std::vector<std::size_t> order(size_mm.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return size_mm[a] > size_mm[b]; });
  if (auto why = nothing_passes(passing)) {
    out.push_back({order.front(), *why});
    return out;
  }
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::size_t big = order[k - 1], small = order[k];
    if (same_sieve(size_mm[big], size_mm[small]))
      out.push_back({small, fmt::format("the {} sieve is listed twice", describe(size_mm[small]))});
    else if (passing[small] > passing[big] + tolerance)
      out.push_back({small, fmt::format("{} % passing the {} sieve exceeds {} % passing the larger {} sieve; % "
                                        "passing cannot increase as the sieve gets smaller",
                                        passing[small], describe(size_mm[small]), passing[big],
                                        describe(size_mm[big]))});
  }
  return out;
}

Gradation make_gradation(std::string name, std::vector<double> size_mm, std::vector<double> passing,
                         double tolerance) {
  auto problems = check_gradation(size_mm, passing, tolerance);
  if (!problems.empty()) throw InputError(fmt::format("gradation '{}': {}", name, problems.front().message));
  std::vector<std::size_t> order(size_mm.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return size_mm[a] > size_mm[b]; });
  Gradation g;
  g.name = std::move(name);
  for (auto i : order) {
    g.size_mm.push_back(size_mm[i]);
    g.percent_passing.push_back(passing[i]);
  }
  return g;
}

std::optional<double> passing_at(const Gradation& g, double d) {
  if (g.size_mm.empty()) return std::nullopt;
  for (std::size_t i = 0; i < g.size_mm.size(); ++i)
    if (same_sieve(g.size_mm[i], d)) return g.percent_passing[i];
  if (d > g.size_mm.front()) {
    if (g.percent_passing.front() >= 100.0) return 100.0;
    return std::nullopt;
  }
  if (d < g.size_mm.back()) return std::nullopt;
  for (std::size_t i = 1; i < g.size_mm.size(); ++i) {
    if (d > g.size_mm[i]) {
      // Log-linear between the neighbouring sieves (as on a semi-log gradation chart).
      const double t = std::log(d / g.size_mm[i]) / std::log(g.size_mm[i - 1] / g.size_mm[i]);
      return g.percent_passing[i] + t * (g.percent_passing[i - 1] - g.percent_passing[i]);
    }
  }
  return std::nullopt;
}

double next_larger_sieve(double size_mm) {
  double best = 0.0;
  for (double s : kSuperpaveSeries)
    if (s > size_mm * (1.0 + 1e-6)) best = s;  // the series is decreasing: the last one above wins
  if (best == 0.0) throw InputError(fmt::format("no Superpave sieve is larger than {} mm", size_mm));
  return best;
}

namespace {
double first_retaining_more_than(const Gradation& g, double pct, const char* what) {
  for (std::size_t i = 0; i < g.size_mm.size(); ++i)
    if (100.0 - g.percent_passing[i] > pct) return g.size_mm[i];
  throw InputError(fmt::format("gradation '{}': no sieve retains more than {} %, so the {} is undefined", g.name,
                               pct, what));
}
}  // namespace

double nominal_maximum_size(const Gradation& g) {
  return next_larger_sieve(first_retaining_more_than(g, 10.0, "nominal maximum aggregate size"));
}

double maximum_size(const Gradation& g) { return next_larger_sieve(nominal_maximum_size(g)); }

double nominal_maximum_particle_size(const Gradation& g) {
  return next_larger_sieve(first_retaining_more_than(g, 15.0, "nominal maximum particle size (Bailey)"));
}

double max_density_passing(double size_mm, double maximum_size_mm) {
  if (!(maximum_size_mm > 0.0) || !(size_mm > 0.0))
    throw InputError(fmt::format("maximum density line: sizes must be positive ({} mm, {} mm)", size_mm,
                                 maximum_size_mm));
  if (size_mm >= maximum_size_mm) return 100.0;
  return 100.0 * std::pow(size_mm / maximum_size_mm, 0.45);
}

std::vector<ControlPoint> control_points(double nmas) {
  using P = ControlPoint;
  const std::optional<double> none;
  if (same_sieve(nmas, 37.5))
    return {P{50.0, 100.0, 100.0}, P{37.5, 90.0, 100.0}, P{25.0, none, 90.0}, P{2.36, 15.0, 41.0},
            P{0.075, 0.0, 6.0}};
  if (same_sieve(nmas, 25.0))
    return {P{37.5, 100.0, 100.0}, P{25.0, 90.0, 100.0}, P{19.0, none, 90.0}, P{2.36, 19.0, 45.0},
            P{0.075, 1.0, 7.0}};
  if (same_sieve(nmas, 19.0))
    return {P{25.0, 100.0, 100.0}, P{19.0, 90.0, 100.0}, P{12.5, none, 90.0}, P{2.36, 23.0, 49.0},
            P{0.075, 2.0, 8.0}};
  if (same_sieve(nmas, 12.5))
    return {P{19.0, 100.0, 100.0}, P{12.5, 90.0, 100.0}, P{9.5, none, 90.0}, P{2.36, 28.0, 58.0},
            P{0.075, 2.0, 10.0}};
  if (same_sieve(nmas, 9.5))
    return {P{12.5, 100.0, 100.0}, P{9.5, 90.0, 100.0}, P{4.75, none, 90.0}, P{2.36, 32.0, 67.0},
            P{0.075, 2.0, 10.0}};
  if (same_sieve(nmas, 4.75))
    return {P{12.5, 100.0, 100.0}, P{9.5, 95.0, 100.0}, P{4.75, 90.0, 100.0}, P{1.18, 30.0, 60.0},
            P{0.075, 6.0, 12.0}};
  throw InputError(fmt::format("NMAS {} mm has no control points (AASHTO M 323: 37.5, 25, 19, 12.5, 9.5, 4.75 mm)",
                               nmas));
}

std::vector<ControlCheck> check_control_points(const Gradation& g, double nmas) {
  std::vector<ControlCheck> out;
  for (const auto& p : control_points(nmas)) {
    ControlCheck c;
    c.point = p;
    for (std::size_t i = 0; i < g.size_mm.size(); ++i)
      if (same_sieve(g.size_mm[i], p.size_mm)) c.passing = g.percent_passing[i];
    // A control sieve above the largest listed one passes 100 % when that sieve does.
    if (!c.passing && !g.size_mm.empty() && p.size_mm > g.size_mm.front() && g.percent_passing.front() >= 100.0)
      c.passing = 100.0;
    // Judged on % passing to 0.1 %, the precision gradations are reported to (AASHTO T 27),
    // so that a blend 0.004 % short of a limit does not fail it.
    const std::optional<double> judged =
        c.passing ? std::optional<double>(std::round(*c.passing * 10.0) / 10.0) : std::nullopt;
    c.pass = judged && (!p.min_pct || *judged >= *p.min_pct) && (!p.max_pct || *judged <= *p.max_pct);
    out.push_back(c);
  }
  return out;
}

bool all_pass(const std::vector<ControlCheck>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const ControlCheck& c) { return c.pass; });
}

std::optional<bool> control_points_pass(const std::vector<ControlCheck>& checks) {
  if (std::any_of(checks.begin(), checks.end(), [](const ControlCheck& c) { return c.passing && !c.pass; })) return false;
  if (std::any_of(checks.begin(), checks.end(), [](const ControlCheck& c) { return !c.passing; })) return std::nullopt;
  return true;
}

double closest_standard_sieve(double size_mm) {
  double best = kBaileySeries[0];
  for (double s : kBaileySeries)
    if (std::abs(s - size_mm) < std::abs(best - size_mm)) best = s;
  return best;
}

void check_bailey_nmps(double nmps_mm) {
  if (!std::isfinite(nmps_mm) || !(nmps_mm > 0.0))
    throw InputError(fmt::format("the Bailey NMPS must be a positive sieve size in mm, not {}", nmps_mm));
  // Vavrik et al. (2002) tabulate NMPS 4.75-37.5 mm. Below 4.75 mm the tertiary control
  // sieve (0.22^3 NMPS) is far under the 0.075 mm sieve; above 100 mm the half sieve is
  // beyond the 50 mm top of the series: the ratios would use the wrong sieves.
  if (nmps_mm < bailey_nmps_min_mm - 1e-9 || nmps_mm > bailey_nmps_max_mm + 1e-9)
    throw InputError(fmt::format("the Bailey NMPS {:g} mm is outside the sizes the method's control sieves cover "
                                 "({:g} to {:g} mm)",
                                 nmps_mm, bailey_nmps_min_mm, bailey_nmps_max_mm));
}

Bailey bailey_ratios(const Gradation& g, std::optional<double> nmps) {
  Bailey b;
  b.nmps_mm = nmps ? *nmps : nominal_maximum_particle_size(g);
  try {
    check_bailey_nmps(b.nmps_mm);
  } catch (const InputError& e) {
    throw InputError(fmt::format("gradation '{}': {}", g.name, e.what()));
  }
  b.half_sieve_mm = closest_standard_sieve(0.5 * b.nmps_mm);
  b.pcs_mm = closest_standard_sieve(0.22 * b.nmps_mm);
  b.scs_mm = closest_standard_sieve(0.22 * b.pcs_mm);
  b.tcs_mm = closest_standard_sieve(0.22 * b.scs_mm);
  auto at = [&](double d, const char* which) {
    auto p = passing_at(g, d);
    if (!p)
      throw InputError(fmt::format("gradation '{}': the Bailey {} ({}) is outside the sieves given", g.name, which,
                                   describe(d)));
    return *p;
  };
  const double hs = at(b.half_sieve_mm, "half sieve"), pcs = at(b.pcs_mm, "primary control sieve"),
               scs = at(b.scs_mm, "secondary control sieve"), tcs = at(b.tcs_mm, "tertiary control sieve");
  if (hs >= 100.0) throw InputError(fmt::format("gradation '{}': 100 % passes the Bailey half sieve, so the CA "
                                                "ratio is undefined", g.name));
  if (pcs <= 0.0 || scs <= 0.0)
    throw InputError(fmt::format("gradation '{}': nothing passes the Bailey control sieves", g.name));
  b.ca_ratio = (hs - pcs) / (100.0 - hs);
  b.fac_ratio = scs / pcs;
  b.faf_ratio = tcs / scs;
  return b;
}

double fineness_modulus(const Gradation& g) {
  static const double sieves[] = {75.0, 37.5, 19.0, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15};
  double sum = 0.0;
  for (double d : sieves) {
    auto p = passing_at(g, d);
    if (!p)
      throw InputError(fmt::format("gradation '{}': the fineness modulus needs % passing the {} sieve", g.name,
                                   describe(d)));
    sum += 100.0 - *p;
  }
  return sum / 100.0;
}

double surface_area(const Gradation& g) {
  static const std::pair<double, double> factors[] = {{4.75, 2.0}, {2.36, 4.0}, {1.18, 8.0},  {0.6, 14.0},
                                                      {0.3, 30.0}, {0.15, 60.0}, {0.075, 160.0}};
  constexpr double ft2_per_lb = 0.09290304 / 0.45359237;  // m^2/kg
  double sum = 2.0 * 100.0;  // the whole sample passes the maximum size
  for (auto [d, f] : factors) {
    auto p = passing_at(g, d);
    if (!p)
      throw InputError(fmt::format("gradation '{}': the surface area needs % passing the {} sieve", g.name,
                                   describe(d)));
    sum += f * *p;
  }
  return sum / 100.0 * ft2_per_lb;
}

double film_thickness_um(double pbe_pct, double gb, double sa, double ps_pct) {
  if (!(pbe_pct >= 0.0 && pbe_pct < 100.0)) throw InputError(fmt::format("Pbe {} % is outside 0-100 %", pbe_pct));
  if (!(gb >= 0.95 && gb <= 1.15)) throw InputError(fmt::format("Gb {} is outside 0.95-1.15", gb));
  if (!(sa > 0.0)) throw InputError(fmt::format("surface area {} m2/kg is not positive", sa));
  if (!(ps_pct > 0.0 && ps_pct <= 100.0)) throw InputError(fmt::format("Ps {} % is outside 0-100 %", ps_pct));
  return 1000.0 * (pbe_pct / gb) / (sa * ps_pct);
}

namespace {

__extension__ typedef __int128 int128;

// v as units / 10^decimals with the fewest decimals (at most 15) that give v back, when
// |units| < 2^53: the decimal a cell or an option was written as (96.54 is 9654 / 10^2).
std::optional<std::pair<std::int64_t, int>> written_decimal(double v) {
  if (!std::isfinite(v)) return std::nullopt;
  double p = 1;
  for (int d = 0; d <= 15; ++d, p *= 10) {
    const double u = std::nearbyint(v * p);
    if (!(std::fabs(u) < 9007199254740992.0)) return std::nullopt;
    if (u / p == v) return std::pair{static_cast<std::int64_t>(u), d};
  }
  return std::nullopt;
}

int128 pow10_128(int d) {
  int128 r = 1;
  for (int i = 0; i < d; ++i) r *= 10;
  return r;
}

// sum_j p_j P_j / sum_j p_j with one rounding, the p_j and P_j taken as the decimals they
// were written as: sum (A_j B_j) / (10^beta sum A_j), A_j = p_j 10^alpha, B_j = P_j 10^beta
// whole numbers. nullopt when a value is not such a decimal, a term passes 128 bits, or
// the reduced fraction's terms pass 2^53 (the caller then divides in doubles).
std::optional<double> exact_weighted_mean(const std::vector<double>& p, const std::vector<double>& P) {
  std::vector<std::pair<std::int64_t, int>> a, b;
  int alpha = 0, beta = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    const auto x = written_decimal(p[j]), y = written_decimal(P[j]);
    if (!x || !y) return std::nullopt;
    a.push_back(*x);
    b.push_back(*y);
    alpha = std::max(alpha, x->second);
    beta = std::max(beta, y->second);
  }
  int128 num = 0, total = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    int128 aj, bj, ab;
    if (__builtin_mul_overflow(int128(a[j].first), pow10_128(alpha - a[j].second), &aj) ||
        __builtin_mul_overflow(int128(b[j].first), pow10_128(beta - b[j].second), &bj) ||
        __builtin_mul_overflow(aj, bj, &ab) || __builtin_add_overflow(num, ab, &num) ||
        __builtin_add_overflow(total, aj, &total))
      return std::nullopt;
  }
  int128 den;
  if (total <= 0 || __builtin_mul_overflow(total, pow10_128(beta), &den)) return std::nullopt;
  int128 x = num < 0 ? -num : num, y = den;
  while (y != 0) {
    const int128 t = x % y;
    x = y;
    y = t;
  }
  if (x > 1) {
    num /= x;
    den /= x;
  }
  const int128 limit = int128(1) << 53;
  if ((num < 0 ? -num : num) >= limit || den >= limit) return std::nullopt;
  return static_cast<double>(num) / static_cast<double>(den);
}

}  // namespace

Gradation combine(const std::vector<Gradation>& stockpiles, const std::vector<double>& proportions,
                  std::string name) {
  if (stockpiles.empty()) throw InputError("a blend needs at least one stockpile");
  if (proportions.size() != stockpiles.size())
    throw InputError(fmt::format("{} proportions given for {} stockpiles", proportions.size(), stockpiles.size()));
  double total = 0.0;
  for (std::size_t j = 0; j < proportions.size(); ++j) {
    if (!std::isfinite(proportions[j]) || proportions[j] < 0.0)
      throw InputError(fmt::format("proportion {} % of stockpile '{}' is negative", proportions[j],
                                   stockpiles[j].name));
    total += proportions[j];
  }
  if (std::abs(total - 100.0) > 0.05)
    throw InputError(fmt::format("the proportions sum to {} %, not 100 %", total));
  Gradation out;
  out.name = std::move(name);
  for (std::size_t i = 0; i < stockpiles.front().size_mm.size(); ++i) {
    const double d = stockpiles.front().size_mm[i];
    double sum = 0.0;
    bool everywhere = true;
    std::vector<double> passing;
    for (std::size_t j = 0; j < stockpiles.size() && everywhere; ++j) {
      const auto& s = stockpiles[j];
      auto it = std::find_if(s.size_mm.begin(), s.size_mm.end(), [&](double x) { return same_sieve(x, d); });
      if (it == s.size_mm.end()) {
        everywhere = false;
      } else {
        passing.push_back(s.percent_passing[static_cast<std::size_t>(it - s.size_mm.begin())]);
        sum += proportions[j] * passing.back();
      }
    }
    if (!everywhere) continue;
    out.size_mm.push_back(d);
    // Over the proportions' own total (within 0.05 of 100), so a 100 %-passing sieve
    // stays 100 and not 100 + rounding, which the gradation checks would refuse; from
    // the decimals as written when they are (25 % x 96.54 + ... is 86.328, not
    // 86.32799999999999).
    const auto exact = exact_weighted_mean(proportions, passing);
    out.percent_passing.push_back(std::min(100.0, exact ? *exact : sum / total));
  }
  if (out.size_mm.empty()) throw InputError("the stockpiles have no sieve in common");
  return out;
}

// ---- summary ---------------------------------------------------------------------------

namespace {

// Runs f; an InputError becomes a note and an empty value.
template <class F>
auto attempt(Summary& a, const char* what, F f) -> std::optional<decltype(f())> {
  try {
    return f();
  } catch (const InputError& e) {
    a.notes.push_back(fmt::format("{}: {} not computed: {}", a.gradation.name, what, e.what()));
    return std::nullopt;
  }
}

}  // namespace

std::vector<Summary> summarize(const std::vector<Gradation>& gradations, const SummaryOptions& o) {
  if (o.nmas_mm) control_points(*o.nmas_mm);  // validates the NMAS
  if (o.nmps_mm) {
    try {
      check_bailey_nmps(*o.nmps_mm);
    } catch (const InputError& e) {
      throw InputError(fmt::format("SummaryOptions::nmps_mm: {}", e.what()));
    }
  }
  if (o.pbe_pct && !o.gb)
    throw InputError("SummaryOptions::pbe_pct needs SummaryOptions::gb (binder specific gravity) for the film thickness");
  std::vector<Summary> all;
  for (const auto& g : gradations) {
    Summary a;
    a.gradation = g;
    a.nmas_mm = attempt(a, "NMAS", [&] { return nominal_maximum_size(g); });
    a.maximum_size_mm = attempt(a, "maximum size", [&] { return maximum_size(g); });
    a.nmps_mm = attempt(a, "NMPS", [&] { return nominal_maximum_particle_size(g); });
    a.control_nmas_mm = o.nmas_mm ? *o.nmas_mm : a.nmas_mm.value_or(0.0);
    if (a.control_nmas_mm > 0.0) {
      auto c = attempt(a, "control points", [&] { return check_control_points(g, a.control_nmas_mm); });
      if (c) a.control = *c;
    }
    a.bailey = attempt(a, "Bailey ratios", [&] { return bailey_ratios(g, o.nmps_mm); });
    a.fineness_modulus = attempt(a, "fineness modulus", [&] { return fineness_modulus(g); });
    a.surface_area_m2_per_kg = attempt(a, "surface area", [&] { return surface_area(g); });
    if (o.pbe_pct && a.surface_area_m2_per_kg) {
      const double ps = o.pb_pct ? 100.0 - *o.pb_pct : 100.0 - *o.pbe_pct;
      a.film_thickness_um = film_thickness_um(*o.pbe_pct, *o.gb, *a.surface_area_m2_per_kg, ps);
    }
    all.push_back(std::move(a));
  }
  return all;
}

}  // namespace mix::gradation
