// Fuzz target: gradations from a table (mix::io::gradations_from_table) and
// what the gradation command computes from them. The first byte chooses the CSV
// options (fuzz_input.hpp) and, in its free bits, the group column ("" = inferred,
// or "stockpile") and whether the gradations are combined into a blend. Errors must
// be mix::Error; every gradation returned must satisfy the reader's own promises.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "mix/error.hpp"
#include "mix/gradation.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/gradation_table.hpp"

namespace mg = mix::gradation;

namespace {

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_gradation: %s\n", what);
  std::abort();
}

template <class F>
void guarded(F&& f) {
  try {
    f();
  } catch (const mix::Error&) {
  }
}

void check(const mg::Gradation& g) {
  if (g.size_mm.size() != g.percent_passing.size()) broken("size and passing counts differ");
  for (std::size_t i = 0; i < g.size_mm.size(); ++i) {
    if (!(g.size_mm[i] > 0) || !std::isfinite(g.size_mm[i])) broken("sieve size not positive and finite");
    if (!(g.percent_passing[i] >= 0 && g.percent_passing[i] <= 100)) broken("passing outside 0-100");
    if (i && !(g.size_mm[i] < g.size_mm[i - 1])) broken("sizes not strictly decreasing");
  }
  for (const auto& s : mg::standard_sieves()) {
    const auto p = mg::passing_at(g, s.size_mm);
    if (p && !(*p >= -1e-9 && *p <= 100 + 1e-9)) broken("passing_at outside 0-100");
  }
  guarded([&] {
    const double nmas = mg::nominal_maximum_size(g);
    if (!(nmas > 0)) broken("NMAS not positive");
    (void)mg::maximum_size(g);
    (void)mg::check_control_points(g, nmas);
  });
  guarded([&] { (void)mg::bailey_ratios(g); });
  guarded([&] {
    const double fm = mg::fineness_modulus(g);
    if (std::isnan(fm)) broken("fineness modulus is NaN");
  });
  guarded([&] {
    const double sa = mg::surface_area(g);
    if (std::isnan(sa)) broken("surface area is NaN");
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto in = mixfuzz::decode_csv_input(data, size);
  in.options.threads = 0;
  try {
    const auto t = mix::io::read_csv(in.text, "fuzz.csv", in.options);
    const auto set = mix::io::gradations_from_table(t, (in.extra & 1) ? "stockpile" : "");
    const std::size_t n = set.gradations.size();
    if (set.first_line.size() != n || set.gsb.size() != n || set.gsa.size() != n) broken("set vectors differ in size");
    if (!set.weights.empty() && set.weights.size() != n) broken("weights count");
    for (const auto& g : set.gradations) check(g);
    if ((in.extra & 2) && n >= 1) {
      std::vector<double> p(n, 100.0 / double(n));
      guarded([&] { check(mg::combine(set.gradations, p)); });
    }
  } catch (const mix::Error&) {
  }
  return 0;
}
