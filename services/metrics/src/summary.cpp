#include "wmr/metrics/summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace wmr::metrics {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

void Accumulate(ErrorTriple& m, const SampleRow& r) {
  m.e1_mm = std::max(m.e1_mm, std::abs(r.e1) * 1e3);
  m.e2_mm = std::max(m.e2_mm, std::abs(r.e2) * 1e3);
  m.e3_deg = std::max(m.e3_deg, std::abs(r.e3) * kRadToDeg);
}

// Sign changes of a wheel speed, ignoring exact zeros, over rows [begin, end).
int SignChanges(const std::vector<SampleRow>& rows, std::size_t begin, std::size_t end,
                double SampleRow::*field) {
  int changes = 0;
  double last = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const double v = rows[i].*field;
    if (v == 0.0) continue;
    if (last != 0.0 && (v > 0.0) != (last > 0.0)) ++changes;
    last = v;
  }
  return changes;
}

nlohmann::json Triple(const ErrorTriple& e) {
  return {{"e1_mm", e.e1_mm}, {"e2_mm", e.e2_mm}, {"e3_deg", e.e3_deg}};
}

template <typename T>
nlohmann::json OrNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

Summary Summarize(const std::vector<SampleRow>& rows, const SummaryOptions& o) {
  if (rows.empty()) throw std::invalid_argument("Summarize: no samples");
  Summary s;
  s.samples = rows.size();
  s.duration_s = rows.back().t - rows.front().t;

  const auto within = [&o](const SampleRow& r) {
    return std::abs(r.e1) < o.tolerance_e12_m && std::abs(r.e2) < o.tolerance_e12_m &&
           std::abs(r.e3) < o.tolerance_e3_rad;
  };
  const double first_joint =
      o.joint_times_s.empty() ? std::numeric_limits<double>::infinity() : o.joint_times_s.front();
  std::size_t horizon = 0;  // rows [0, horizon) lie before the first joint
  while (horizon < rows.size() && rows[horizon].t < first_joint) ++horizon;
  std::optional<std::size_t> converged;
  if (horizon > 0 && within(rows[horizon - 1])) {
    std::size_t i = horizon - 1;
    while (i > 0 && within(rows[i - 1])) --i;
    converged = i;
  }

  if (converged) {
    s.convergence_time_s = rows[*converged].t;
    ErrorTriple m;
    double sq = 0.0;
    for (std::size_t i = *converged; i < rows.size(); ++i) {
      Accumulate(m, rows[i]);
      const double dv = (rows[i].v_weld - o.nu_r_m_s) * 1e3;
      sq += dv * dv;
    }
    s.max_abs_error_after_convergence = m;
    s.welding_speed_rms_error_mm_s = std::sqrt(sq / static_cast<double>(rows.size() - *converged));
    s.sign_changes_right_after = SignChanges(rows, *converged, rows.size(), &SampleRow::w_rw);
    s.sign_changes_left_after = SignChanges(rows, *converged, rows.size(), &SampleRow::w_lw);
  }
  Accumulate(s.final_error, rows.back());

  std::size_t chatter_end = 0;
  while (chatter_end < rows.size() && rows[chatter_end].t < rows.front().t + o.chatter_window_s) {
    ++chatter_end;
  }
  s.sign_changes_right_first = SignChanges(rows, 0, chatter_end, &SampleRow::w_rw);
  s.sign_changes_left_first = SignChanges(rows, 0, chatter_end, &SampleRow::w_lw);

  s.torch_min_mm = s.torch_max_mm = rows.front().l * 1e3;
  for (const SampleRow& r : rows) {
    s.peak_torque_right_nm = std::max(s.peak_torque_right_nm, std::abs(r.tau_r));
    s.peak_torque_left_nm = std::max(s.peak_torque_left_nm, std::abs(r.tau_l));
    s.torch_min_mm = std::min(s.torch_min_mm, r.l * 1e3);
    s.torch_max_mm = std::max(s.torch_max_mm, r.l * 1e3);
  }

  // Segments: [joint_{i-1}, joint_i); the last runs to the end of the run.
  const std::size_t n_segments = o.joint_times_s.size() + 1;
  for (std::size_t k = 0; k < n_segments; ++k) {
    SegmentStats seg;
    seg.index = k;
    seg.kind = k < o.segment_kinds.size() ? o.segment_kinds[k] : "line";
    seg.t_start_s = k == 0 ? rows.front().t : o.joint_times_s[k - 1];
    seg.t_end_s = k < o.joint_times_s.size() ? o.joint_times_s[k] : rows.back().t;
    if (seg.t_start_s > rows.back().t) break;
    for (const SampleRow& r : rows) {
      if (r.t >= seg.t_start_s && (r.t < seg.t_end_s || k + 1 == n_segments)) {
        Accumulate(seg.max_abs_error, r);
      }
    }
    s.segments.push_back(seg);
  }
  for (const double tj : o.joint_times_s) {
    if (tj > rows.back().t) break;
    JointStats j;
    j.t_s = tj;
    for (const SampleRow& r : rows) {
      if (std::abs(r.t - tj) <= o.joint_window_s) Accumulate(j.max_abs_error, r);
    }
    s.joints.push_back(j);
  }
  return s;
}

nlohmann::json ToJson(const Summary& s, const SummaryOptions& o) {
  nlohmann::json j;
  j["samples"] = s.samples;
  j["duration_s"] = s.duration_s;
  j["convergence_criterion"] = {
      {"e12_mm", o.tolerance_e12_m * 1e3},
      {"e3_deg", o.tolerance_e3_rad * kRadToDeg},
      {"held_until_s", o.joint_times_s.empty() ? nlohmann::json(nullptr)
                                               : nlohmann::json(o.joint_times_s.front())}};
  j["convergence_time_s"] = OrNull(s.convergence_time_s);
  j["max_abs_error_after_convergence"] =
      s.max_abs_error_after_convergence ? Triple(*s.max_abs_error_after_convergence) : nullptr;
  j["final_error"] = Triple(s.final_error);
  j["welding_speed_rms_error_mm_s"] = OrNull(s.welding_speed_rms_error_mm_s);
  j["wheel_sign_changes_first_5s"] = {{"right", s.sign_changes_right_first},
                                      {"left", s.sign_changes_left_first}};
  j["wheel_sign_changes_after_convergence"] =
      s.sign_changes_right_after ? nlohmann::json{{"right", *s.sign_changes_right_after},
                                                  {"left", *s.sign_changes_left_after}}
                                 : nlohmann::json(nullptr);
  j["peak_torque_nm"] = {{"right", s.peak_torque_right_nm}, {"left", s.peak_torque_left_nm}};
  j["torch_length_mm"] = {{"min", s.torch_min_mm}, {"max", s.torch_max_mm}};
  j["segments"] = nlohmann::json::array();
  for (const SegmentStats& seg : s.segments) {
    j["segments"].push_back({{"index", seg.index},
                             {"kind", seg.kind},
                             {"t_start_s", seg.t_start_s},
                             {"t_end_s", seg.t_end_s},
                             {"max_abs_error", Triple(seg.max_abs_error)}});
  }
  j["joints"] = nlohmann::json::array();
  for (const JointStats& jt : s.joints) {
    j["joints"].push_back({{"t_s", jt.t_s},
                           {"window_s", o.joint_window_s},
                           {"max_abs_error", Triple(jt.max_abs_error)}});
  }
  return j;
}

}  // namespace wmr::metrics
