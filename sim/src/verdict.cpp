#include "wmr/sim/verdict.hpp"

#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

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

ClaimCheck CheckSensitivityClaim(const std::map<std::string, nlohmann::json>& sweeps) {
  const std::string id = "paper-claim-ii-sensitivity";
  const std::string claim =
      "(ii) with the controllable torch the system is less sensitive to the control parameters "
      "than with the fixed torch (every gain 0.25x to 4x, paired random draws)";
  const nlohmann::json* c = Find(sweeps, kSensitivityControllable);
  const nlohmann::json* f = Find(sweeps, kSensitivityFixed);
  if (!c || !f) {
    return Missing(id, claim, std::string(c ? kSensitivityFixed : kSensitivityControllable));
  }
  const auto count = [](const nlohmann::json& j) {
    return std::to_string(j["converged"].get<long>()) + "/" + std::to_string(j["runs"].get<long>());
  };
  std::string measured = "converged: controllable " + count(*c) + ", fixed-torch-e2 " + count(*f);
  if (const nlohmann::json* p = Find(sweeps, kSensitivityPaperFixed)) {
    measured += ", the paper's fixed torch (21) " + count(*p);
  }
  const double fc = (*c)["converged_fraction"].get<double>();
  const double ff = (*f)["converged_fraction"].get<double>();
  if ((*c)["converged"].get<long>() < kSensitivityMinConverged ||
      (*f)["converged"].get<long>() < kSensitivityMinConverged) {
    return {id, claim, measured,
            "not comparable: fewer than " + std::to_string(kSensitivityMinConverged) +
                " converged runs in a sweep, so its spreads say nothing",
            false};
  }
  // Indicators of low sensitivity (sim/README.md, "Sensitivity"): a larger converged fraction,
  // and for each figure a smaller spread p90 - p10 over the converged runs, in the figure's own
  // unit. The ratio p90 / p10 is shown beside it but not judged: a figure near zero (max abs(e2)
  // of 1e-5 mm with the torch) makes it large while the performance is at its best.
  int for_controllable = fc >= ff ? 1 : 0;
  measured +=
      "; spread p90-p10 over the converged runs, controllable vs fixed-torch-e2 (ratio "
      "fixed/controllable; p90/p10 of each):";
  const std::vector<std::pair<const char*, const char*>> figures = {
      {"convergence_time_s", "convergence time [s]"},
      {"max_e2_mm", "max abs(e2) after convergence [mm]"},
      {"welding_speed_rms_error_mm_s", "welding-speed RMS error [mm/s]"}};
  bool first = true;
  for (const auto& [key, label] : figures) {
    const auto& jc = (*c)["over_converged_runs"][key];
    const auto& jf = (*f)["over_converged_runs"][key];
    const double sc = jc["spread_p90_minus_p10"].get<double>();
    const double sf = jf["spread_p90_minus_p10"].get<double>();
    const auto rel = [](const nlohmann::json& q) {
      return q["spread_p90_over_p10"].is_number()
                 ? Fmt("%.3g", q["spread_p90_over_p10"].get<double>())
                 : std::string("undefined");
    };
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s %.3g vs %.3g (%.2f; %s vs %s)", label, sc, sf,
                  sc > 0.0 ? sf / sc : 0.0, rel(jc).c_str(), rel(jf).c_str());
    measured += std::string(first ? " " : ", ") + buf;
    first = false;
    for_controllable += sc < sf ? 1 : 0;
  }
  // Majority of the four indicators; a tie cannot rank the two torches.
  const std::string score = std::to_string(for_controllable) + " of 4 indicators";
  if (for_controllable >= 3) {
    return {id, claim, measured, "reproduced: " + score + " favour the controllable torch", true};
  }
  if (for_controllable <= 1) {
    return {id, claim, measured, "refuted: " + score + " favour the controllable torch", true};
  }
  return {id, claim, measured, "not comparable: a tie, " + score + " favour the controllable torch",
          false};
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
