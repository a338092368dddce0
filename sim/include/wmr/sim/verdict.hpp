#pragma once
// The paper's claims, checked against the summaries of the paper's runs.

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace wmr::sim {

/// One claim of the paper and what was measured.
struct ClaimCheck {
  std::string id;
  std::string claim;     ///< what the paper (or MODEL.md) says
  std::string measured;  ///< what the run shows
  std::string outcome;   ///< "reproduced", "not reproduced", or "refuted (expected)"
  bool ok{false};        ///< the outcome is the one this project expects
};

/// `summaries` maps a scenario name (paper-controllable-sat, paper-controllable-sgn,
/// paper-fixed-sat, fixed-e2-sat) to its summary.json. A missing run is a failed check.
std::vector<ClaimCheck> CheckPaperClaims(const std::map<std::string, nlohmann::json>& summaries);

/// A Markdown table of the checks with a one-line verdict.
std::string VerdictMarkdown(const std::vector<ClaimCheck>& checks);

}  // namespace wmr::sim
