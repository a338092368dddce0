#pragma once
// The figures of merit of a run, computed from its sample table alone (so the in-process
// runner, the DDS session launcher and a recording all yield the same summary).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "wmr/metrics/samples.hpp"

namespace wmr::metrics {

struct SummaryOptions {
  double nu_r_m_s{0.0075};
  /// Times at which the reference passes a joint of the path (arc length / ν_r).
  std::vector<double> joint_times_s;
  /// Names of the path's segments, in order ("line", "arc"), for the per-segment table.
  std::vector<std::string> segment_kinds;
  double tolerance_e12_m{0.5e-3};
  double tolerance_e3_rad{0.5 * 3.14159265358979323846 / 180.0};
  double joint_window_s{2.0};  ///< half-width of the window around a joint
  double chatter_window_s{5.0};
};

struct ErrorTriple {
  double e1_mm{0}, e2_mm{0}, e3_deg{0};
};

struct SegmentStats {
  std::size_t index{0};
  std::string kind;
  double t_start_s{0}, t_end_s{0};
  ErrorTriple max_abs_error;
};

struct JointStats {
  double t_s{0};
  ErrorTriple max_abs_error;  ///< within ±joint_window_s
};

struct Summary {
  std::size_t samples{0};
  double duration_s{0};
  /// The first time after which |e1|, |e2| < 0.5 mm and |e3| < 0.5° hold until the first joint
  /// (or the end); empty if never.
  std::optional<double> convergence_time_s;
  std::optional<ErrorTriple> max_abs_error_after_convergence;
  ErrorTriple final_error;
  std::optional<double> welding_speed_rms_error_mm_s;  ///< after convergence
  int sign_changes_right_first{0}, sign_changes_left_first{0};
  std::optional<int> sign_changes_right_after, sign_changes_left_after;
  double peak_torque_right_nm{0}, peak_torque_left_nm{0};
  double torch_min_mm{0}, torch_max_mm{0};
  std::vector<SegmentStats> segments;
  std::vector<JointStats> joints;
};

/// Throws std::invalid_argument on an empty table.
Summary Summarize(const std::vector<SampleRow>& rows, const SummaryOptions& options);

/// The summary.json layout documented in sim/README.md.
nlohmann::json ToJson(const Summary& summary, const SummaryOptions& options);

}  // namespace wmr::metrics
