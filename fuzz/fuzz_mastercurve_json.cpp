// Fuzz target: the saved master-curve fit that `mixtool mastercurve FIT.json --predict`
// reads, mix::mastercurve::load, then every curve it accepts handed to
// mix::mastercurve::predict, which checks the curve again. Errors must be mix::Error; a
// prediction returned must be finite and its interval must hold it.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "mix/error.hpp"
#include "mix/mastercurve.hpp"

namespace {

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_mastercurve_json: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto curves =
        mix::mastercurve::load(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    for (const auto& n : curves) {
      for (double T : {-20.0, 4.4, 21.1, 54.4}) {
        for (double x : {0.01, 1.0, 25.0, 60.0}) {
          try {
            const auto p = mix::mastercurve::predict(n.curve, T, x);
            if (!std::isfinite(p.modulus) || !std::isfinite(p.lower) || !std::isfinite(p.upper))
              broken("predict returned a non-finite modulus or interval");
            if (!(p.lower <= p.modulus && p.modulus <= p.upper)) broken("predict interval does not hold the modulus");
          } catch (const mix::Error&) {
          }
        }
      }
    }
  } catch (const mix::Error&) {
  }
  return 0;
}
