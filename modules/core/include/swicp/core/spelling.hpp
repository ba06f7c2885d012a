#pragma once
// "Did you mean ...?" for every name a user types (keys, sections, classes, options, scenarios).
// Header-only so that plugins, which link nothing but the C ABI, suggest names the same way.
#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace swicp {

/// Levenshtein distance (insertions, deletions, substitutions each cost 1).
inline std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The closest candidate by edit distance, or "" when nothing is reasonably close (more than a third
/// of the word, and at least 3 edits, away).
inline std::string closestMatch(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(3, word.size() / 3) + 1;
  for (const auto& candidate : candidates) {
    const std::size_t d = editDistance(word, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = candidate;
    }
  }
  return best;
}

}  // namespace swicp
