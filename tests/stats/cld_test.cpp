#include <catch2/catch.hpp>

#include <random>
#include <set>

#include "mix/stats/cld.hpp"

using mix::stats::compact_letter_display;

namespace {

using Matrix = std::vector<std::vector<bool>>;

Matrix none(std::size_t k) { return Matrix(k, std::vector<bool>(k, false)); }

void differ(Matrix& m, std::size_t i, std::size_t j) { m[i][j] = m[j][i] = true; }

bool share(const std::string& a, const std::string& b) {
  for (char c : a)
    if (b.find(c) != std::string::npos) return true;
  return false;
}

// The defining property: share a letter exactly when not significantly different.
void check_property(const Matrix& d, const std::vector<std::string>& letters) {
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i + 1; j < d.size(); ++j) {
      INFO("groups " << i << " (" << letters[i] << ") and " << j << " (" << letters[j] << ")");
      CHECK(share(letters[i], letters[j]) == !d[i][j]);
    }
}

// No letter can be dropped from any group without breaking the property.
void check_no_redundant_letter(const Matrix& d, const std::vector<std::string>& letters) {
  for (std::size_t g = 0; g < letters.size(); ++g)
    for (std::size_t pos = 0; pos < letters[g].size(); ++pos) {
      auto reduced = letters;
      reduced[g].erase(pos, 1);
      bool still_ok = !reduced[g].empty();
      for (std::size_t h = 0; h < d.size() && still_ok; ++h)
        if (h != g && !d[g][h] && !share(reduced[g], reduced[h])) still_ok = false;
      INFO("letter " << letters[g][pos] << " of group " << g << " (" << letters[g] << ") is redundant");
      CHECK_FALSE(still_ok);
    }
}

}  // namespace

TEST_CASE("all groups equal share one letter", "[cld]") {
  auto r = compact_letter_display(none(4), {1, 2, 3, 4});
  CHECK(r.letters == std::vector<std::string>{"a", "a", "a", "a"});
  CHECK(r.letter_count == 1);
}

TEST_CASE("all groups different: one letter each, 'a' for the highest mean", "[cld]") {
  Matrix d = none(4);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = i + 1; j < 4; ++j) differ(d, i, j);
  auto r = compact_letter_display(d, {2.0, 5.0, 1.0, 3.0});
  CHECK(r.letters == std::vector<std::string>{"c", "a", "d", "b"});
}

TEST_CASE("a chain: only the ends differ", "[cld]") {
  Matrix d = none(3);
  differ(d, 0, 2);
  auto r = compact_letter_display(d, {3.0, 2.0, 1.0});
  CHECK(r.letters == std::vector<std::string>{"a", "ab", "b"});
}

TEST_CASE("tied means get the same letters", "[cld]") {
  Matrix d = none(4);
  differ(d, 0, 2);
  differ(d, 0, 3);
  differ(d, 1, 2);
  differ(d, 1, 3);
  auto r = compact_letter_display(d, {5.0, 5.0, 1.0, 1.0});
  CHECK(r.letters == std::vector<std::string>{"a", "a", "b", "b"});
}

TEST_CASE("Piepho (2004) style overlapping groups", "[cld]") {
  // Means descending A..E; A differs from C, D, E; B from E; C from E.
  Matrix d = none(5);
  differ(d, 0, 2);
  differ(d, 0, 3);
  differ(d, 0, 4);
  differ(d, 1, 4);
  differ(d, 2, 4);
  auto r = compact_letter_display(d, {10, 9, 8, 7, 6});
  CHECK(r.letters == std::vector<std::string>{"a", "ab", "b", "bc", "c"});
  check_property(d, r.letters);
  check_no_redundant_letter(d, r.letters);
}

TEST_CASE("random significance patterns: property holds and no letter is redundant", "[cld]") {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t k = 2 + rng() % 9;
    Matrix d = none(k);
    std::vector<double> means(k);
    std::uniform_real_distribution<double> u(0, 1);
    const double density = u(rng);
    for (std::size_t i = 0; i < k; ++i) {
      means[i] = u(rng);
      for (std::size_t j = i + 1; j < k; ++j)
        if (u(rng) < density) differ(d, i, j);
    }
    auto r = compact_letter_display(d, means);
    check_property(d, r.letters);
    check_no_redundant_letter(d, r.letters);
    // 'a' goes with the highest mean.
    std::size_t best = 0;
    for (std::size_t i = 1; i < k; ++i)
      if (means[i] > means[best]) best = i;
    CHECK(r.letters[best].find('a') != std::string::npos);
  }
}
