#include "mix/error.hpp"

#include <catch2/catch.hpp>

#include <exception>
#include <string>

using namespace mix;

namespace {
// Rethrows `e` relabelled and reports what a caller catching by kind would see.
template <class E>
std::string relabel_kind(const E& e) {
  try {
    rethrow_with_message(e, std::string("where: ") + e.what());
  } catch (const InputError& x) {
    CHECK(x.code() == ExitCode::bad_input);
    return std::string("input ") + x.what();
  } catch (const NumericalError& x) {
    CHECK(x.code() == ExitCode::numerical);
    return std::string("numerical ") + x.what();
  } catch (const IoError& x) {
    CHECK(x.code() == ExitCode::io);
    return std::string("io ") + x.what();
  } catch (const Error& x) {
    return "error " + std::to_string(int(x.code())) + " " + x.what();
  }
  return "none";
}
}  // namespace

TEST_CASE("error: a relabelled error keeps its kind and exit code", "[error]") {
  CHECK(relabel_kind(InputError("bad cell")) == "input where: bad cell");
  CHECK(relabel_kind(NumericalError("singular")) == "numerical where: singular");
  CHECK(relabel_kind(IoError("disk full")) == "io where: disk full");
  // a plain Error stays plain, with its own code (not turned into an InputError by it)
  CHECK(relabel_kind(Error("stopped", ExitCode::failure)) == "error 1 where: stopped");
  CHECK(relabel_kind(Error("plain")) == "error 2 where: plain");
  // caught as the base class, the dynamic kind is still what is rethrown
  const Error& as_base = NumericalError("diverged");
  CHECK(relabel_kind(as_base) == "numerical where: diverged");
  // with_message does not throw by itself
  const auto p = with_message(IoError("x"), "y");
  CHECK_THROWS_AS(std::rethrow_exception(p), IoError);
}
