#include "wmr/sim/verdict.hpp"

#include <cstdio>
#include <sstream>

namespace wmr::sim {
namespace {

std::string Fmt(const char* fmt, double v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

const nlohmann::json* Find(const std::map<std::string, nlohmann::json>& s, const std::string& n) {
  const auto it = s.find(n);
  return it == s.end() ? nullptr : &it->second;
}

ClaimCheck Missing(const std::string& id, const std::string& claim, const std::string& run) {
  return {id, claim, "run " + run + " missing", "not measured", false};
}

}  // namespace

std::vector<ClaimCheck> CheckPaperClaims(const std::map<std::string, nlohmann::json>& s) {
  std::vector<ClaimCheck> out;
  if (const nlohmann::json* j = Find(s, "paper-controllable-sat")) {
    const auto& t = (*j)["convergence_time_s"];
    const bool conv = t.is_number() && t.get<double>() < 3.0;
    out.push_back({"controllable-sat-converges-3s",
                   "controllable torch, smoothed: errors converge in about 3 s",
                   t.is_number() ? Fmt("converged at %.2f s", t.get<double>()) : "never converged",
                   conv ? "reproduced" : "not reproduced", conv});
    const auto& rms = (*j)["welding_speed_rms_error_mm_s"];
    const bool speed = rms.is_number() && rms.get<double>() < 1.0;
    out.push_back({"controllable-sat-welding-speed", "welding-point speed stays near 7.5 mm/s",
                   rms.is_number() ? Fmt("RMS error %.3f mm/s after convergence", rms.get<double>())
                                   : "no convergence",
                   speed ? "reproduced" : "not reproduced", speed});
    const auto& rev = (*j)["wheel_sign_changes_after_convergence"];
    const bool smooth = rev.is_object() && rev["right"] == 0 && rev["left"] == 0;
    out.push_back({"controllable-sat-no-reversal",
                   "with sat the wheels do not change direction (implementable on the motors)",
                   rev.is_object() ? "wheel sign changes after convergence: right " +
                                         rev["right"].dump() + ", left " + rev["left"].dump()
                                   : "no convergence",
                   smooth ? "reproduced" : "not reproduced", smooth});
    double worst = 0.0;
    for (const auto& jt : (*j)["joints"]) {
      worst = std::max({worst, jt["max_abs_error"]["e1_mm"].get<double>(),
                        jt["max_abs_error"]["e2_mm"].get<double>()});
    }
    const bool corners = worst < 0.5;
    out.push_back({"corners-small", "corners (line-arc joints) cause quick, small error changes",
                   Fmt("largest abs(e1), abs(e2) within 2 s of a joint: %.3f mm", worst),
                   corners ? "reproduced" : "not reproduced", corners});
  } else {
    out.push_back(Missing("controllable-sat-converges-3s", "controllable torch converges in 3 s",
                          "paper-controllable-sat"));
  }
  if (const nlohmann::json* j = Find(s, "paper-controllable-sgn")) {
    const int n = (*j)["wheel_sign_changes_first_5s"]["right"].get<int>() +
                  (*j)["wheel_sign_changes_first_5s"]["left"].get<int>();
    const bool chatter = n > 100;
    out.push_back({"controllable-sgn-chatters",
                   "without smoothing the wheel speeds chatter at the 10 ms sampling rate",
                   "wheel sign changes in the first 5 s: " + std::to_string(n),
                   chatter ? "reproduced" : "not reproduced", chatter});
  } else {
    out.push_back(Missing("controllable-sgn-chatters", "sgn chatters", "paper-controllable-sgn"));
  }
  if (const nlohmann::json* j = Find(s, "paper-fixed-sat")) {
    const auto& t = (*j)["convergence_time_s"];
    const double e2 = (*j)["final_error"]["e2_mm"].get<double>();
    // MODEL.md predicts that (21) has no term pulling e2 back: the claim should fail.
    const bool refuted = !t.is_number() && e2 > 1.0;
    out.push_back({"fixed-converges-15s", "fixed torch: errors converge in about 15 s",
                   t.is_number() ? Fmt("converged at %.2f s", t.get<double>())
                                 : Fmt("never converged: e2 stays at %.2f mm", e2),
                   refuted ? "refuted (expected: e2 is not driven to 0 by (21))" : "reproduced",
                   refuted});
  } else {
    out.push_back(Missing("fixed-converges-15s", "fixed torch converges", "paper-fixed-sat"));
  }
  if (const nlohmann::json* j = Find(s, "fixed-e2-sat")) {
    const auto& t = (*j)["convergence_time_s"];
    const bool conv = t.is_number();
    out.push_back({"fixed-e2-converges", "the corrected fixed-torch law converges all three errors",
                   conv ? Fmt("converged at %.2f s", t.get<double>()) : "never converged",
                   conv ? "reproduced" : "not reproduced", conv});
  } else {
    out.push_back(Missing("fixed-e2-converges", "fixed-e2 converges", "fixed-e2-sat"));
  }
  return out;
}

std::string VerdictMarkdown(const std::vector<ClaimCheck>& checks) {
  std::ostringstream md;
  bool all = true;
  for (const auto& c : checks) all = all && c.ok;
  md << "# Verdict: " << (all ? "PASS" : "FAIL")
     << " — every claim came out as this project expects\n\n";
  if (!all) md << "At least one claim did not come out as expected; see the table.\n\n";
  md << "| check | claim | measured | outcome | as expected |\n|---|---|---|---|---|\n";
  for (const auto& c : checks) {
    md << "| " << c.id << " | " << c.claim << " | " << c.measured << " | " << c.outcome << " | "
       << (c.ok ? "yes" : "**no**") << " |\n";
  }
  return md.str();
}

}  // namespace wmr::sim
