// de Larrard's compressible packing model (mix/packing.hpp): its analytic limits.
#include <catch2/catch.hpp>

#include <cmath>

#include "mix/error.hpp"
#include "mix/packing.hpp"

using mix::packing::classes_passing;
using mix::packing::compressible_packing;
using mix::packing::SizeClass;

TEST_CASE("one size class packs at beta, and at beta K/(1 + K) under compaction index K") {
  // K = (1/β)/(1/φ − 1/β) solved for φ
  for (double beta : {0.55, 0.64, 0.71})
    for (double k : {4.1, 9.0, 100.0}) {
      const auto r = compressible_packing({{1.0, 1.0, beta}}, k);
      CHECK(r.virtual_packing == Approx(beta).epsilon(1e-14));
      CHECK(r.packing == Approx(beta * k / (1.0 + k)).epsilon(1e-12));
    }
}

TEST_CASE("classes of one size and one beta pack as one class") {
  const auto r = compressible_packing({{2.0, 0.3, 0.6}, {2.0, 0.5, 0.6}, {2.0, 0.2, 0.6}}, 9.0);
  CHECK(r.virtual_packing == Approx(0.6).epsilon(1e-14));
  CHECK(r.packing == Approx(0.6 * 9.0 / 10.0).epsilon(1e-12));
}

TEST_CASE("two sizes without interaction: the Furnas limit") {
  // d2/d1 → 0: a12, b21 → 0, so γ1 = β/(1 − y2) (coarse dominant) and γ2 = β/(1 − (1 − β) y1)
  // (fine dominant); γ is greatest, β(2 − β), at y1 = 1/(2 − β) (Furnas 1931).
  const double beta = 0.64, ratio = 1e-12;
  for (double y1 : {0.3, 0.6, 0.9}) {
    const auto r = compressible_packing({{1.0, y1, beta}, {ratio, 1 - y1, beta}}, 1e6);
    const double g1 = beta / (1 - (1 - y1)), g2 = beta / (1 - (1 - beta) * y1);
    CHECK(r.virtual_packing == Approx(std::min(g1, g2)).epsilon(1e-5));
    CHECK(r.dominant_class == (g1 < g2 ? 0u : 1u));
  }
  auto gamma = [&](double y1) {
    return compressible_packing({{1.0, y1, beta}, {ratio, 1 - y1, beta}}, 1e6).virtual_packing;
  };
  const double y_star = 1 / (2 - beta);
  CHECK(gamma(y_star) == Approx(beta * (2 - beta)).epsilon(1e-5));
  for (double dy : {-0.01, 0.01, -0.1, 0.1}) CHECK(gamma(y_star + dy) < gamma(y_star));
}

TEST_CASE("packing grows with the compaction index towards the virtual packing") {
  const std::vector<SizeClass> c{{1.8, 0.35, 0.6}, {0.85, 0.22, 0.6}, {0.42, 0.17, 0.6}, {0.03, 0.26, 0.6}};
  double last = 0;
  for (double k : {4.1, 4.75, 9.0, 50.0, 1e4}) {
    const auto r = compressible_packing(c, k);
    CHECK(r.packing > last);
    CHECK(r.packing < r.virtual_packing);
    last = r.packing;
  }
  const auto r = compressible_packing(c, 1e9);
  CHECK(r.packing == Approx(r.virtual_packing).epsilon(1e-6));
  // fractions are normalised: the same classes scaled give the same packing
  auto scaled = c;
  for (auto& s : scaled) s.volume_fraction *= 7;
  CHECK(compressible_packing(scaled, 9.0).packing == Approx(compressible_packing(c, 9.0).packing).epsilon(1e-14));
}

TEST_CASE("a wider fines gradation packs denser: Indiana Cat 3 against Rep. SP5") {
  // Table 5.3 (Cat 3) and the Rep. SP5 blend (datasets/sp5_gradations.csv) below 2.36 mm:
  // Cat 3's fines hold more filler (10.5 % of the fines, against 5.9 %) and more of
  // 1.18–2.36 mm, so they pack denser (a wider spread of sizes fills more voids).
  mix::gradation::Gradation cat3{"cat3", {12.5, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075},
                                 {100, 95.6, 60.1, 38.1, 24.6, 16.1, 9.5, 5.3, 4.0}};
  mix::gradation::Gradation sp5{"sp5", {12.5, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075},
                                {98.9, 90.7, 55.7, 42.2, 30.5, 18.6, 8.6, 4.3, 2.5}};
  const auto c = classes_passing(cat3, 2.36, 0.6, 0.4), s = classes_passing(sp5, 2.36, 0.6, 0.4);
  REQUIRE(c.size() == 6);
  CHECK(c[0].size_mm == Approx(std::sqrt(2.36 * 1.18)));
  CHECK(c[0].volume_fraction == Approx((38.1 - 24.6) / 38.1));
  CHECK(c[5].size_mm == Approx(0.03));
  CHECK(c[5].volume_fraction == Approx(4.0 / 38.1));
  double sum = 0;
  for (const auto& k : c) sum += k.volume_fraction;
  CHECK(sum == Approx(1.0).epsilon(1e-12));
  for (double k : {4.1, 9.0}) CHECK(compressible_packing(c, k).packing > compressible_packing(s, k).packing);
}

TEST_CASE("bad packing inputs are refused naming the field") {
  auto msg = [](auto f) {
    try {
      f();
    } catch (const mix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(msg([] { compressible_packing({{1, 1, 0.6}, {-1, 1, 0.6}}, 9); }).find("classes[1].size_mm -1") !=
        std::string::npos);
  CHECK(msg([] { compressible_packing({{1, -0.1, 0.6}}, 9); }).find("classes[0].volume_fraction") != std::string::npos);
  CHECK(msg([] { compressible_packing({{1, 1, 1.0}}, 9); }).find("classes[0].residual_packing 1") != std::string::npos);
  CHECK(msg([] { compressible_packing({{1, 0, 0.6}}, 9); }).find("no class") != std::string::npos);
  CHECK(msg([] { compressible_packing({{1, 1, 0.6}}, 0); }).find("compaction_index 0") != std::string::npos);
  CHECK(msg([] { compressible_packing({{1, 1, 0.6}}, NAN); }).find("compaction_index") != std::string::npos);
  mix::gradation::Gradation g{"g", {4.75, 2.36}, {50, 20}};
  CHECK(msg([&] { classes_passing(g, 3.0, 0.6, 0.4); }).find("top_mm 3") != std::string::npos);
  CHECK(msg([&] { classes_passing(g, 2.36, 0.6, 1.5); }).find("pan_size_ratio 1.5") != std::string::npos);
  CHECK(classes_passing(mix::gradation::Gradation{"g", {4.75, 2.36}, {50, 0}}, 2.36, 0.6, 0.4).empty());
}
