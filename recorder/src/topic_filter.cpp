#include "wmr/recorder/topic_filter.hpp"

namespace wmr::recorder {

bool GlobMatch(std::string_view pattern, std::string_view text) noexcept {
  // Greedy matching with backtracking to the last star only: O(|pattern| * |text|) worst case.
  std::size_t p = 0;
  std::size_t t = 0;
  std::size_t star = std::string_view::npos;
  std::size_t star_t = 0;
  while (t < text.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      star_t = t;
    } else if (p < pattern.size() && pattern[p] == text[t]) {
      ++p;
      ++t;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      t = ++star_t;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool TopicFilter::Accepts(std::string_view topic) const noexcept {
  for (const auto& e : exclude_) {
    if (GlobMatch(e, topic)) return false;
  }
  if (allow_.empty()) return true;
  for (const auto& a : allow_) {
    if (GlobMatch(a, topic)) return true;
  }
  return false;
}

}  // namespace wmr::recorder
