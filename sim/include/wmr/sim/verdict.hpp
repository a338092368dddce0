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

/// The sweeps claim (ii) is judged on (sweeps/*.yaml): the controllable torch and the corrected
/// fixed torch (the paper's (21) as printed never converges, so it is reported beside them).
inline constexpr const char* kSensitivityControllable = "controllable-random";
inline constexpr const char* kSensitivityFixed = "fixed-e2-random";
inline constexpr const char* kSensitivityPaperFixed = "paper-fixed-random";
/// Fewer converged runs than this in either sweep: the spreads are not comparable.
inline constexpr int kSensitivityMinConverged = 20;

/// Claim (ii), "with the controllable torch the system is less sensitive to the control
/// parameters": `sweeps` maps a sweep name to its sweep.json (SweepStatistics). The measure and
/// the rule are in sim/README.md, "Sensitivity". outcome: "reproduced", "refuted" or
/// "not comparable: <reason>"; ok when the comparison could be decided.
ClaimCheck CheckSensitivityClaim(const std::map<std::string, nlohmann::json>& sweeps);

/// A Markdown table of the checks with a one-line verdict.
std::string VerdictMarkdown(const std::vector<ClaimCheck>& checks);

}  // namespace wmr::sim
