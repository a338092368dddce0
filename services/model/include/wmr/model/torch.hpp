#pragma once
// The torch slider: a rate-limited axis with travel limits.

namespace wmr::model {

/// The paper gives no slider limits; these defaults are assumptions (see services/model/README).
struct TorchParams {
  double l_min_m{0.10};
  double l_max_m{0.30};
  double max_rate_m_s{0.05};
};

/// Throws std::invalid_argument naming the bad field (l_min < l_max, rate > 0).
void Validate(const TorchParams& p);

/// The slider rate actually achieved for a commanded rate: clipped to ±max_rate, and zero when
/// it would drive the slider past a travel limit. Real-time safe.
double TorchRate(double l_m, double commanded_rate_m_s, const TorchParams& p);

}  // namespace wmr::model
