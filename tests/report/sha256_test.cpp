// SHA-256 of the report's provenance against FIPS 180-4's examples (NIST CSRC
// "Example Algorithms", SHA256.pdf / SHA2_Additional.pdf) and sha256sum's digests
// of the shipped NIST StRD files (tests/data/nist/SHA256SUMS).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "report/sha256.hpp"

using mix::report::detail::sha256_file;
using mix::report::detail::sha256_hex;

TEST_CASE("SHA-256 of the FIPS 180-4 example messages", "[report][sha256]") {
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 448 bits: the padding needs a second block.
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrs"
                   "mnopqrstnopqrstu") == "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  CHECK(sha256_hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("SHA-256 of files equals sha256sum's", "[report][sha256]") {
  const std::filesystem::path dir = MIX_NIST_DIR;
  std::ifstream sums(dir / "SHA256SUMS");
  REQUIRE(sums);
  std::string digest, name;
  int checked = 0;
  while (sums >> digest >> name) {
    INFO(name);
    CHECK(sha256_file(dir / name) == digest);
    ++checked;
  }
  CHECK(checked >= 5);
  CHECK_THROWS_WITH(sha256_file(dir / "no such file"), Catch::Contains("no such file"));
}
