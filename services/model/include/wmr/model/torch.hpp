#pragma once
// The torch slider: a rate-limited axis with travel limits.

#include <algorithm>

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
/// it would drive the slider past a travel limit. Real-time safe. Inline: the plant's RK4 calls
/// it in every derivative.
inline double TorchRate(double l_m, double commanded_rate_m_s, const TorchParams& p) {
  const double r = std::clamp(commanded_rate_m_s, -p.max_rate_m_s, p.max_rate_m_s);
  if ((l_m >= p.l_max_m && r > 0.0) || (l_m <= p.l_min_m && r < 0.0)) return 0.0;
  return r;
}

}  // namespace wmr::model
