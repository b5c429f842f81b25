// Standalone driver for the fuzz targets when they are not built with libFuzzer
// (gcc, the normal test suite): runs LLVMFuzzerTestOneInput on every file given (or
// every regular file of a directory given), then on `-runs=N` deterministic mutations
// of them (fixed seed: bit flips, byte changes, inserted bytes and tokens, deletions,
// duplicated stretches, splices of two inputs). A target reports a finding by
// aborting, so a regression fails the test. Usage:
//   fuzz_csv_replay [-runs=N] [-seed=S] [-max_len=L] FILE|DIR...
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

// splitmix64: the same sequence on every platform and compiler.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n ? static_cast<std::size_t>(next() % n) : 0; }
};

constexpr std::string_view tokens[] = {
    ",", ";", "\t", "\"", "\"\"", "\n", "\r\n", "#", ".", "-", "e", "E", "0", "9", "1e308", "-1e308", "1e-320",
    "inf", "-inf", "nan", "NA", "", "\xef\xbb\xbf", "\xc2\xb5m", "#4", "3/4\"", "1-1/2in", "No. 200", "mm",
    "percent_passing", "sieve_mm", "stockpile", "null", "true", "[]", "{}", "\"curves\"", "\"values\"",
    "\"covariance\"", "1e999", "-0", "18446744073709551616", "population", "options,population,0.5"};

void mutate_once(Bytes& b, const std::vector<Bytes>& pool, Rng& rng) {
  const std::size_t n = b.size();
  switch (rng.below(8)) {
    case 0:  // flip a bit
      if (n) b[rng.below(n)] ^= static_cast<std::uint8_t>(1u << rng.below(8));
      break;
    case 1:  // replace a byte
      if (n) b[rng.below(n)] = static_cast<std::uint8_t>(rng.next());
      break;
    case 2: {  // insert random bytes
      const std::size_t at = rng.below(n + 1), k = 1 + rng.below(4);
      Bytes ins(k);
      for (auto& c : ins) c = static_cast<std::uint8_t>(rng.next());
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), ins.begin(), ins.end());
      break;
    }
    case 3: {  // insert a token
      const auto t = tokens[rng.below(std::size(tokens))];
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng.below(n + 1)), t.begin(), t.end());
      break;
    }
    case 4: {  // delete a stretch
      if (!n) break;
      const std::size_t at = rng.below(n), k = 1 + rng.below(std::min<std::size_t>(n - at, 16));
      b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + k));
      break;
    }
    case 5: {  // duplicate a stretch (repeated rows, columns, digits)
      if (!n) break;
      const std::size_t at = rng.below(n), k = 1 + rng.below(std::min<std::size_t>(n - at, 64));
      const Bytes copy(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + k));
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(rng.below(n + 1)), copy.begin(), copy.end());
      break;
    }
    case 6: {  // splice: head of this input, tail of another
      const Bytes& o = pool[rng.below(pool.size())];
      const std::size_t cut = rng.below(n + 1), from = rng.below(o.size() + 1);
      b.resize(cut);
      b.insert(b.end(), o.begin() + static_cast<std::ptrdiff_t>(from), o.end());
      break;
    }
    default:  // change a digit (numbers stay numbers, but different ones)
      for (std::size_t tries = 0; tries < 8 && n; ++tries) {
        auto& c = b[rng.below(n)];
        if (c >= '0' && c <= '9') {
          c = static_cast<std::uint8_t>('0' + rng.below(10));
          break;
        }
      }
  }
}

void run(const Bytes& b) {
  // A buffer of exactly the input's size, so that reads past it are caught under ASan.
  std::vector<std::uint8_t> copy(b);
  LLVMFuzzerTestOneInput(copy.empty() ? nullptr : copy.data(), copy.size());
}

void add_file(const std::filesystem::path& p, std::vector<Bytes>& pool) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s\n", p.string().c_str());
    std::exit(2);
  }
  pool.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t runs = 2000, max_len = 8192;
  std::uint64_t seed = 20;
  std::vector<std::filesystem::path> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("-runs=", 0) == 0) runs = std::stoull(a.substr(6));
    else if (a.rfind("-seed=", 0) == 0) seed = std::stoull(a.substr(6));
    else if (a.rfind("-max_len=", 0) == 0) max_len = std::stoull(a.substr(9));
    else paths.emplace_back(a);
  }
  std::vector<std::filesystem::path> files;
  for (const auto& p : paths) {
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else {
      files.push_back(p);
    }
  }
  std::sort(files.begin(), files.end());  // directory order is not deterministic
  std::vector<Bytes> pool;
  for (const auto& f : files) add_file(f, pool);
  if (pool.empty()) {
    std::fprintf(stderr, "replay: no input files\n");
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  for (const auto& b : pool) run(b);
  Rng rng{seed};
  for (std::size_t i = 0; i < runs; ++i) {
    Bytes b = pool[rng.below(pool.size())];
    const std::size_t k = 1 + rng.below(4);
    for (std::size_t j = 0; j < k; ++j) mutate_once(b, pool, rng);
    if (b.size() > max_len) b.resize(max_len);
    run(b);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("replay: %zu seed inputs and %zu mutations (seed %llu) in %.2f s, no finding\n", pool.size(), runs,
              static_cast<unsigned long long>(seed), s);
  return 0;
}
