#pragma once
// The matched disturbance f of (11)-(12), in wheel-acceleration space [rad/s^2].

#include <cstdint>

#include "wmr/model/robot.hpp"

namespace wmr::model {

/// The paper's "random noise of mean 0 with variance 0.2", bounded by |f_i| <= 0.5: each
/// component is drawn from N(0, stddev²) and clipped to ±bound, once per control sample.
struct DisturbanceParams {
  bool enabled{true};
  double stddev{0.4472135954999579};  ///< √0.2
  double bound{0.5};
  std::uint64_t seed{1};
};

void Validate(const DisturbanceParams& p);

/// A seeded generator whose sequence is the same on every platform: a 64-bit xoshiro256**
/// stream and Box-Muller, both spelled out here (the standard library's normal_distribution is
/// not portable across implementations).
class DisturbanceGenerator {
 public:
  explicit DisturbanceGenerator(const DisturbanceParams& params);
  /// The disturbance to hold over the next control sample. Zero when disabled.
  Vec2 Next();

 private:
  double Uniform();  // in (0, 1]
  double Gaussian();
  DisturbanceParams params_;
  std::uint64_t s_[4];
  bool has_spare_{false};
  double spare_{0.0};
};

}  // namespace wmr::model
