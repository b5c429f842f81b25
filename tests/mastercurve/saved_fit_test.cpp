// mix::mastercurve::save / load: the saved-fit file of `mixtool mastercurve --save`.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "mix/error.hpp"
#include "mix/mastercurve.hpp"

namespace mc = mix::mastercurve;

namespace {

// A sigmoid with polynomial shifts, written by hand: log|E*| = δ + α/(1 + e^(β + γ log fr)),
// log aT = a1 (T − Tr) + a2 (T − Tr)².
const char* hand_written = R"({"format": "mixtool-mastercurve-fit", "version": 1, "kind": "estar",
  "model": "sigmoid", "shift": "polynomial", "tref_C": 6, "unit": "GPa",
  "curves": [{"mix": "B34", "names": ["delta", "alpha", "beta", "gamma", "a1", "a2"],
    "values": [-1.0, 3.0, -0.5, -0.4, -0.12, 0.001],
    "covariance": [[0.01, 0, 0, 0, 0, 0], [0, 0.01, 0, 0, 0, 0], [0, 0, 0.01, 0, 0, 0],
                   [0, 0, 0, 0.001, 0, 0], [0, 0, 0, 0, 1e-5, 0], [0, 0, 0, 0, 0, 1e-8]],
    "dof": 18, "shift_temperatures_C": []}]})";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

std::string load_error(const std::string& text) {
  try {
    mc::load(text, "fit.json");
  } catch (const mix::InputError& e) {
    return e.what();
  }
  FAIL("load accepted: " << text);
  return {};
}

}  // namespace

TEST_CASE("a hand-written saved fit loads and predicts the sigmoid", "[mastercurve][saved]") {
  const auto curves = mc::load(hand_written, "fit.json");
  REQUIRE(curves.size() == 1);
  const auto& c = curves[0].curve;
  CHECK(curves[0].mix == "B34");
  CHECK(c.model == mc::Model::sigmoid);
  CHECK(c.shift == mc::Shift::polynomial);
  CHECK(c.tref_C == 6.0);
  CHECK(c.unit == "GPa");
  CHECK(c.dof == 18);
  // At Tref and 1 Hz: log fr = 0, so log|E*| = δ + α/(1 + e^β).
  const auto p = mc::predict(c, 6.0, 1.0);
  CHECK(std::log10(p.modulus) == Approx(-1.0 + 3.0 / (1.0 + std::exp(-0.5))).epsilon(1e-12));
  // At 16 °C: log aT = −0.12·10 + 0.001·100 = −1.1.
  CHECK(mc::predict(c, 16.0, 1.0).log10_aT == Approx(-1.1).epsilon(1e-12));
}

TEST_CASE("save then load gives the same curves bit for bit", "[mastercurve][saved]") {
  auto curves = mc::load(hand_written, "fit.json");
  curves[0].curve.p[0] = 1.0 / 3.0;  // a value with no short decimal form
  curves[0].curve.covariance(1, 2) = curves[0].curve.covariance(2, 1) = 1e-300;
  curves.push_back(curves[0]);
  curves[1].mix = "RG3 \"quoted\"";
  const auto text = mc::save(curves);
  CHECK(text.back() == '\n');
  const auto again = mc::load(text, "again.json");
  REQUIRE(again.size() == 2);
  CHECK(again[1].mix == "RG3 \"quoted\"");
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(again[i].curve.names == curves[i].curve.names);
    CHECK(again[i].curve.p == curves[i].curve.p);
    CHECK(again[i].curve.covariance == curves[i].curve.covariance);
    CHECK(again[i].curve.dof == curves[i].curve.dof);
  }
  CHECK(mc::save(again) == text);
  CHECK_THROWS_AS(mc::save({}), mix::InputError);
}

TEST_CASE("a bad saved fit is refused naming the JSON field", "[mastercurve][saved]") {
  const std::string good = hand_written;
  CHECK(load_error("{") .find("fit.json: not a JSON master curve fit") == 0);
  CHECK(load_error(replaced(good, R"("format": "mixtool-mastercurve-fit", )", "")) ==
        "fit.json: the fit file has no \"format\" (write the file with mix::mastercurve::save)");
  CHECK(load_error(replaced(good, R"("version": 1)", R"("version": 2)")).find("unsupported fit file version") !=
        std::string::npos);
  // Found by the long fuzz run (fuzz/corpus/mastercurve_json/found_version_beyond_int): a
  // version beyond int (read by nlohmann as the double 2e19) was converted to int, UB.
  for (const char* v : {"19999999999999999999", "-1", "1e300", "\"1\"", "null"})
    CHECK(load_error(replaced(good, R"("version": 1)", std::string(R"("version": )") + v)) ==
          "fit.json: unsupported fit file version (this mixtool reads version 1)");
  CHECK(load_error(replaced(good, "[0, 0.01, 0, 0, 0, 0]", R"([0, 0.01, "x", 0, 0, 0])")) ==
        "fit.json: curves[0].covariance[1][2] must be a finite number, not \"x\"");
  CHECK(load_error(replaced(good, "[0, 0.01, 0, 0, 0, 0]", "[0, -0.01, 0, 0, 0, 0]")) ==
        "fit.json: curves[0].covariance[1][1] is a variance and cannot be negative (-0.01)");
  CHECK(load_error(replaced(good, R"("dof": 18)", R"("dof": 0)")) ==
        "fit.json: curves[0].dof must be a whole number >= 1, not 0");
  CHECK(load_error(replaced(good, R"("dof": 18)", R"("dof": 1.5)")) ==
        "fit.json: curves[0].dof must be a whole number >= 1, not 1.5");
  CHECK(load_error(replaced(good, R"("tref_C": 6)", R"("tref_C": -300)")) ==
        "fit.json: \"tref_C\" = -300 °C is at or below absolute zero");
  CHECK(load_error(replaced(good, R"(, "a2"])", "]")) ==
        "fit.json: curve 'B34': 5 parameter names, but the sigmoid curve with polynomial shift factors has 6");
  CHECK(load_error(replaced(good, "-1.0, 3.0", "null, 3.0")) ==
        "fit.json: curves[0].values[0] ('delta') must be a finite number, not null");
  const auto curves_at = good.find(R"("curves": [)");
  CHECK(load_error(good.substr(0, curves_at) + R"("curves": []})") == "fit.json: the fit file holds no curves");
}

TEST_CASE("matrix_json: rows of numbers, non-finite entries as null", "[mastercurve][save]") {
  Eigen::MatrixXd m(2, 3);
  m << 1.5, -2.0, 0.0, std::numeric_limits<double>::quiet_NaN(), 1e-300, std::numeric_limits<double>::infinity();
  CHECK(mc::matrix_json(m).dump() == "[[1.5,-2.0,0.0],[null,1e-300,null]]");
  CHECK(mc::matrix_json(Eigen::MatrixXd(0, 0)).dump() == "[]");
}
