#pragma once
// What the CSV-based fuzz targets share: the first byte of an input chooses the
// reader's options, the rest is the file's text. Seeds made from datasets/*.csv get
// the prefix '@' (detected delimiter, decimal point), see fuzz/CMakeLists.txt.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "mix/io/csv.hpp"

namespace mixfuzz {

struct CsvInput {
  mix::io::CsvOptions options;   // threads = 1 (one pass)
  unsigned threads = 2;          // thread count of the parallel parse compared with it
  std::uint8_t extra = 0;        // bits 5-7 of the option byte, for the target's own use
  std::string_view text;
};

// Option byte: bits 0-1 delimiter (detect, ',', ';', tab), bit 2 decimal comma,
// bits 3-4 parallel threads (2, 3, 4, 7), bits 5-7 free.
inline CsvInput decode_csv_input(const std::uint8_t* data, std::size_t size) {
  CsvInput in;
  const std::uint8_t opt = size ? data[0] : 0;
  static constexpr char delimiters[] = {0, ',', ';', '\t'};
  static constexpr unsigned thread_counts[] = {2, 3, 4, 7};
  in.options.delimiter = delimiters[opt & 3];
  in.options.decimal = (opt & 4) ? ',' : '.';
  in.options.threads = 1;
  in.threads = thread_counts[(opt >> 3) & 3];
  in.extra = static_cast<std::uint8_t>(opt >> 5);
  if (size) in.text = std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1);
  return in;
}

}  // namespace mixfuzz
