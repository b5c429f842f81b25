#pragma once
// SHA-256 (FIPS 180-4) of a byte string or a file, as lowercase hex: the report's
// provenance names each input by its hash, as `sha256sum` prints it.
#include <filesystem>
#include <string>
#include <string_view>

namespace mix::report::detail {

std::string sha256_hex(std::string_view bytes);
// Throws IoError naming the file when it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace mix::report::detail
