#pragma once
// Which topics a recorder or a replay takes: an allow list and a block list of patterns where `*`
// matches any run of characters (slashes included). Pure.

#include <string>
#include <string_view>
#include <vector>

namespace wmr::recorder {

// True if `text` matches `pattern` (`*` = any sequence, possibly empty; every other character
// matches itself). Linear in the input for the usual patterns.
bool GlobMatch(std::string_view pattern, std::string_view text) noexcept;

class TopicFilter {
 public:
  // An empty allow list allows every topic; a topic in the block list is refused even if allowed.
  TopicFilter(std::vector<std::string> allow, std::vector<std::string> exclude)
      : allow_(std::move(allow)), exclude_(std::move(exclude)) {}
  TopicFilter() = default;

  bool Accepts(std::string_view topic) const noexcept;

 private:
  std::vector<std::string> allow_;
  std::vector<std::string> exclude_;
};

}  // namespace wmr::recorder
