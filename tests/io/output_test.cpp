// One-line messages (mix/io/output.hpp; issue 20, defect 4).
#include <catch2/catch.hpp>

#include <string>

#include "mix/io/output.hpp"


TEST_CASE("printable: control characters of a message on one line", "[output]") {
  CHECK(mix::io::printable("group 'a\nb'") == "group 'a\\nb'");
  CHECK(mix::io::printable("x\r\ny\tz") == "x\\r\\ny\\tz");
  CHECK(mix::io::printable(std::string("a\0b\x1b\x7f", 5)) == "a\\x00b\\x1B\\x7F");
  CHECK(mix::io::printable("°C, µm and 'quotes' kept") == "°C, µm and 'quotes' kept");
}
