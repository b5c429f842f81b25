// Fuzz target: the saved master-curve fit that `mixtool mastercurve FIT.json --predict`
// reads. The loader, load_saved(), is in tools/cmd_mastercurve.cpp (anonymous
// namespace, not in libmix), so this target compiles that translation unit in
// (#include below) and calls it on the input written to a temporary file, then hands
// every curve it accepts to the library's mix::mastercurve::predict, which checks the
// curve again. Errors must be mix::Error; a prediction returned must be finite and
// its interval must hold it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "cmd_mastercurve.cpp"  // NOLINT: the loader under test (see above)

namespace {

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_mastercurve_json: %s\n", what);
  std::abort();
}

const std::string& scratch_path() {
  // Never destroyed, so that the atexit handler can still remove the file.
  static const std::string* path = [] {
    const char* dir = std::getenv("TMPDIR");
    auto* p = new std::string(std::string(dir && *dir ? dir : "/tmp") + "/mixtool_fuzz_fit_" +
                              std::to_string(::getpid()) + ".json");
    std::atexit([] { std::remove(scratch_path().c_str()); });
    return p;
  }();
  return *path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) broken("cannot write the scratch file");
  if (size && std::fwrite(data, 1, size, f) != size) broken("short write of the scratch file");
  std::fclose(f);
  try {
    const auto curves = mixtool::load_saved(path);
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
