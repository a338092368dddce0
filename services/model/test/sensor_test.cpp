#include "wmr/model/sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "wmr/model/torch.hpp"

namespace wmr::model {
namespace {

TEST(Potentiometer, RoundTripWithinOneQuantisationStep) {
  const PotentiometerParams p{};
  const double step_linear = p.linear_full_scale_m / 1023.0;
  const double step_angle = p.angle_full_scale_rad / 1023.0;
  for (double e2 = -0.015; e2 <= 0.015; e2 += 0.0013) {
    for (double e3 = -0.4; e3 <= 0.4; e3 += 0.037) {
      const TrackingErrors truth{-p.roller_radius_m * std::sin(e3), e2, e3};
      const TrackingErrors back = ErrorsFromPotentiometers(ReadPotentiometers(truth, p), p);
      EXPECT_NEAR(back.e3_rad, e3, step_angle / 2 + 1e-12);
      // e2 carries the linear step plus the effect of the angle step through r_s(1 − cos e3).
      EXPECT_NEAR(back.e2_m, e2, step_linear / 2 + p.roller_radius_m * step_angle + 1e-12);
      EXPECT_NEAR(back.e1_m, truth.e1_m, p.roller_radius_m * step_angle);
    }
  }
}

TEST(Potentiometer, ClampsToTheConverterRange) {
  const PotentiometerParams p{};
  const PotentiometerReading hi = ReadPotentiometers({0.0, 1.0, 1.0}, p);
  const PotentiometerReading lo = ReadPotentiometers({0.0, -1.0, -1.0}, p);
  EXPECT_EQ(hi.linear_raw, 1023);
  EXPECT_EQ(hi.angle_raw, 1023);
  EXPECT_EQ(lo.linear_raw, 0);
  EXPECT_EQ(lo.angle_raw, 0);
}

TEST(Potentiometer, RejectsBadParams) {
  PotentiometerParams p{};
  p.adc_bits = 0;
  EXPECT_THROW(Validate(p), std::invalid_argument);
  p = {};
  p.linear_full_scale_m = 0.0;
  EXPECT_THROW(Validate(p), std::invalid_argument);
}

TEST(Torch, RateAndTravelLimits) {
  const TorchParams t{};
  EXPECT_DOUBLE_EQ(TorchRate(0.2, 1.0, t), t.max_rate_m_s);
  EXPECT_DOUBLE_EQ(TorchRate(0.2, -1.0, t), -t.max_rate_m_s);
  EXPECT_DOUBLE_EQ(TorchRate(t.l_max_m, 0.01, t), 0.0);
  EXPECT_DOUBLE_EQ(TorchRate(t.l_max_m, -0.01, t), -0.01);
  EXPECT_DOUBLE_EQ(TorchRate(t.l_min_m, -0.01, t), 0.0);
  TorchParams bad{};
  bad.l_min_m = 0.4;
  EXPECT_THROW(Validate(bad), std::invalid_argument);
}

}  // namespace
}  // namespace wmr::model
