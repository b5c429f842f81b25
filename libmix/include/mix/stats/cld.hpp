#pragma once
// Compact letter display by the insert-absorb algorithm with the sweep step of
// Piepho (2004, J. Comput. Graph. Stat. 13:456-466): two groups share a letter
// exactly when they are not significantly different; no letter is redundant;
// letters are ordered so that 'a' marks the group with the highest mean.
#include <cstddef>
#include <string>
#include <vector>

namespace mix::stats {

struct LetterDisplay {
  // letters[g] for each group, e.g. "a", "ab", "c"; the letter alphabet is
  // a..z then A..Z; past 52 letters, tokens "a2".."Z2", ... joined by '.'.
  std::vector<std::string> letters;
  std::size_t letter_count = 0;
};

// `different[i][j]` (symmetric) says whether groups i and j differ significantly;
// `means` orders the letters.
LetterDisplay compact_letter_display(const std::vector<std::vector<bool>>& different,
                                     const std::vector<double>& means);

}  // namespace mix::stats
