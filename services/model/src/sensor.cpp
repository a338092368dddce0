#include "wmr/model/sensor.hpp"

#include <algorithm>
#include <cmath>

#include "wmr/model/validate.hpp"

namespace wmr::model {
namespace {

double MaxCount(int bits) { return static_cast<double>((1u << bits) - 1u); }

std::uint16_t Quantise(double value, double full_scale, int bits) {
  const double max = MaxCount(bits);
  const double counts = std::round((value / full_scale + 0.5) * max);
  return static_cast<std::uint16_t>(std::clamp(counts, 0.0, max));
}

double Dequantise(std::uint16_t raw, double full_scale, int bits) {
  return (static_cast<double>(raw) / MaxCount(bits) - 0.5) * full_scale;
}

}  // namespace

void Validate(const PotentiometerParams& p) {
  RequireNonNegative("sensor.roller_radius_m", p.roller_radius_m);
  RequirePositive("sensor.linear_full_scale_m", p.linear_full_scale_m);
  RequirePositive("sensor.angle_full_scale", p.angle_full_scale_rad);
  RequireInRange("sensor.adc_bits", p.adc_bits, 1, 16);
}

PotentiometerReading ReadPotentiometers(const TrackingErrors& e, const PotentiometerParams& p) {
  const double linear = e.e2_m + p.roller_radius_m * (1.0 - std::cos(e.e3_rad));
  return {Quantise(linear, p.linear_full_scale_m, p.adc_bits),
          Quantise(e.e3_rad, p.angle_full_scale_rad, p.adc_bits)};
}

TrackingErrors ErrorsFromPotentiometers(const PotentiometerReading& raw,
                                        const PotentiometerParams& p) {
  const double linear = Dequantise(raw.linear_raw, p.linear_full_scale_m, p.adc_bits);
  const double e3 = Dequantise(raw.angle_raw, p.angle_full_scale_rad, p.adc_bits);
  return {-p.roller_radius_m * std::sin(e3), linear - p.roller_radius_m * (1.0 - std::cos(e3)), e3};
}

}  // namespace wmr::model
