#include "wmr/model/disturbance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wmr/model/validate.hpp"

namespace wmr::model {
namespace {

std::uint64_t SplitMix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

void Validate(const DisturbanceParams& p) {
  RequireNonNegative("disturbance.stddev", p.stddev);
  RequireNonNegative("disturbance.bound", p.bound);
}

DisturbanceGenerator::DisturbanceGenerator(const DisturbanceParams& params) : params_(params) {
  Validate(params_);
  std::uint64_t x = params_.seed;
  for (auto& word : s_) word = SplitMix64(x);
}

double DisturbanceGenerator::Uniform() {
  // xoshiro256**.
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return (static_cast<double>(result >> 11) + 1.0) * 0x1.0p-53;
}

double DisturbanceGenerator::Gaussian() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double radius = std::sqrt(-2.0 * std::log(Uniform()));
  const double angle = 2.0 * std::numbers::pi * Uniform();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Vec2 DisturbanceGenerator::Next() {
  if (!params_.enabled) return Vec2::Zero();
  const double f1 = std::clamp(params_.stddev * Gaussian(), -params_.bound, params_.bound);
  const double f2 = std::clamp(params_.stddev * Gaussian(), -params_.bound, params_.bound);
  return {f1, f2};
}

}  // namespace wmr::model
