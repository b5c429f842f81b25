#include "mix/stats/cld.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>

#include "mix/error.hpp"

namespace mix::stats {
namespace {

// A letter column as a bit set over the groups.
class Bits {
 public:
  explicit Bits(std::size_t n = 0) : w_((n + 63) / 64, 0) {}
  void set(std::size_t i) { w_[i >> 6] |= std::uint64_t(1) << (i & 63); }
  void reset(std::size_t i) { w_[i >> 6] &= ~(std::uint64_t(1) << (i & 63)); }
  bool test(std::size_t i) const { return (w_[i >> 6] >> (i & 63)) & 1; }
  bool subset_of(const Bits& o) const {
    for (std::size_t k = 0; k < w_.size(); ++k)
      if (w_[k] & ~o.w_[k]) return false;
    return true;
  }
  bool operator==(const Bits& o) const { return w_ == o.w_; }
  bool none() const {
    return std::all_of(w_.begin(), w_.end(), [](std::uint64_t x) { return x == 0; });
  }

 private:
  std::vector<std::uint64_t> w_;
};

std::string letter_name(std::size_t i) {
  static const char* alphabet = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
  const std::size_t round = i / 52;
  std::string s(1, alphabet[i % 52]);
  if (round) s += std::to_string(round + 1);
  return s;
}

}  // namespace

LetterDisplay compact_letter_display(const std::vector<std::vector<bool>>& different,
                                     const std::vector<double>& means) {
  const std::size_t k = means.size();
  if (different.size() != k) throw InputError("letter display: significance matrix and means differ in size");
  LetterDisplay out;
  out.letters.assign(k, "");
  if (k == 0) return out;

  // Insert: start with one letter shared by all groups.
  std::vector<Bits> cols;
  Bits all(k);
  for (std::size_t i = 0; i < k; ++i) all.set(i);
  cols.push_back(all);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j) {
      if (!different[i][j]) continue;
      // Split every column holding both i and j into one without i and one without j,
      // then absorb: drop new columns contained in an existing one.
      std::vector<Bits> next;
      std::vector<Bits> fresh;
      next.reserve(cols.size() + 4);
      for (auto& c : cols) {
        if (c.test(i) && c.test(j)) {
          Bits a = c, b = c;
          a.reset(i);
          b.reset(j);
          fresh.push_back(std::move(a));
          fresh.push_back(std::move(b));
        } else {
          next.push_back(std::move(c));
        }
      }
      const std::size_t old = next.size();
      for (auto& f : fresh) {
        bool absorbed = false;
        for (std::size_t m = 0; m < next.size() && !absorbed; ++m) absorbed = f.subset_of(next[m]);
        if (!absorbed) {
          // A fresh column may contain a fresh one added earlier: keep the larger.
          for (std::size_t m = old; m < next.size();) {
            if (next[m].subset_of(f)) {
              next.erase(next.begin() + static_cast<std::ptrdiff_t>(m));
            } else {
              ++m;
            }
          }
          next.push_back(std::move(f));
        }
      }
      cols = std::move(next);
    }
  }

  // Sweep (Piepho 2004): remove a group from a letter when every non-different
  // pair it covers is still covered by another letter; drop letters left unneeded.
  auto share_other = [&](std::size_t a, std::size_t b, std::size_t skip) {
    for (std::size_t c = 0; c < cols.size(); ++c)
      if (c != skip && cols[c].test(a) && cols[c].test(b)) return true;
    return false;
  };
  for (std::size_t c = 0; c < cols.size(); ++c) {
    for (std::size_t g = 0; g < k; ++g) {
      if (!cols[c].test(g)) continue;
      bool needed = false;
      for (std::size_t h = 0; h < k && !needed; ++h)
        if (h != g && cols[c].test(h) && !different[g][h] && !share_other(g, h, c)) needed = true;
      // A group's only letter also stays (every group needs at least one).
      bool only = true;
      for (std::size_t o = 0; o < cols.size() && only; ++o)
        if (o != c && cols[o].test(g)) only = false;
      if (!needed && !only) cols[c].reset(g);
    }
  }
  cols.erase(std::remove_if(cols.begin(), cols.end(), [](const Bits& b) { return b.none(); }), cols.end());
  // Letters that are now subsets of others are redundant too.
  for (std::size_t c = 0; c < cols.size();) {
    bool redundant = false;
    for (std::size_t o = 0; o < cols.size() && !redundant; ++o)
      if (o != c && cols[c].subset_of(cols[o]) && !(cols[c] == cols[o] && o > c)) redundant = true;
    if (redundant) cols.erase(cols.begin() + static_cast<std::ptrdiff_t>(c));
    else ++c;
  }

  // Order letters: 'a' for the column whose best group has the highest mean.
  std::vector<std::size_t> order(cols.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> key(cols.size(), -std::numeric_limits<double>::infinity());
  std::vector<double> key2(cols.size(), -std::numeric_limits<double>::infinity());
  for (std::size_t c = 0; c < cols.size(); ++c) {
    double sum = 0;
    int cnt = 0;
    for (std::size_t g = 0; g < k; ++g)
      if (cols[c].test(g)) {
        key[c] = std::max(key[c], means[g]);
        sum += means[g];
        ++cnt;
      }
    key2[c] = cnt ? sum / cnt : key[c];
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (key[a] != key[b]) return key[a] > key[b];
    return key2[a] > key2[b];
  });
  out.letter_count = cols.size();
  const bool long_names = cols.size() > 52;
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const Bits& c = cols[order[rank]];
    const std::string name = letter_name(rank);
    for (std::size_t g = 0; g < k; ++g)
      if (c.test(g)) {
        if (long_names && !out.letters[g].empty()) out.letters[g] += '.';
        out.letters[g] += name;
      }
  }
  return out;
}

}  // namespace mix::stats
