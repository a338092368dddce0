#include "wmr/model/disturbance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace wmr::model {
namespace {

TEST(Disturbance, SameSeedSameSequenceAndBounded) {
  DisturbanceParams p{};
  p.seed = 42;
  DisturbanceGenerator a(p);
  DisturbanceGenerator b(p);
  for (int i = 0; i < 10000; ++i) {
    const Vec2 fa = a.Next();
    const Vec2 fb = b.Next();
    ASSERT_EQ(fa, fb);
    ASSERT_LE(fa.cwiseAbs().maxCoeff(), p.bound);
  }
  p.seed = 43;
  DisturbanceGenerator c(p);
  DisturbanceGenerator d(DisturbanceParams{.seed = 42});
  EXPECT_NE(c.Next(), d.Next());
}

TEST(Disturbance, StatisticsOfTheClippedGaussian) {
  DisturbanceParams p{};
  p.bound = 100.0;  // unclipped: check mean 0 and variance 0.2
  DisturbanceGenerator g(p);
  const int n = 200000;
  double sum = 0.0;
  double sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 f = g.Next();
    sum += f.sum();
    sum2 += f.squaredNorm();
  }
  const double mean = sum / (2.0 * n);
  const double var = sum2 / (2.0 * n) - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(var, 0.2, 0.005);
}

TEST(Disturbance, DisabledIsZero) {
  DisturbanceGenerator g(DisturbanceParams{.enabled = false});
  EXPECT_EQ(g.Next(), Vec2::Zero());
}

}  // namespace
}  // namespace wmr::model
