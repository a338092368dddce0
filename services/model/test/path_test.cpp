#include "wmr/model/path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace wmr::model {
namespace {

TEST(Path, PaperDefaultGeometry) {
  const Path path = Path::PaperDefault();
  EXPECT_NEAR(path.length_m(), 0.30 + 0.25 * std::numbers::pi / 2 + 0.40, 1e-12);
  const auto joints = path.JointArcLengths();
  ASSERT_EQ(joints.size(), 2u);
  EXPECT_NEAR(joints[0], 0.30, 1e-15);
  // End of the arc: centre of the turn at (0.58, 0.65), end point (0.83, 0.65) heading +y.
  const PathPoint end_of_arc = path.At(joints[1]);
  EXPECT_NEAR(end_of_arc.pose.x_m, 0.83, 1e-12);
  EXPECT_NEAR(end_of_arc.pose.y_m, 0.65, 1e-12);
  EXPECT_NEAR(end_of_arc.pose.phi_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_EQ(path.At(0.1).curvature_1_m, 0.0);
  EXPECT_NEAR(path.At(0.4).curvature_1_m, 4.0, 1e-12);
}

TEST(Path, PositionAndTangentAreContinuousAndUnitSpeed) {
  const Path path({0.0, 0.0, 0.3}, {LineSegment{0.1}, ArcSegment{0.2, 1.0}, ArcSegment{0.15, -2.0},
                                    LineSegment{0.05}});
  const double h = 1e-6;
  for (double s = h; s < path.length_m() + 0.1; s += 0.0037) {
    const Pose2 a = path.At(s - h).pose;
    const Pose2 b = path.At(s + h).pose;
    const double dx = (b.x_m - a.x_m) / (2 * h);
    const double dy = (b.y_m - a.y_m) / (2 * h);
    EXPECT_NEAR(std::hypot(dx, dy), 1.0, 1e-6) << "s=" << s;
    EXPECT_NEAR(std::atan2(dy, dx), WrapAngle(path.At(s).pose.phi_rad), 1e-5) << "s=" << s;
  }
}

TEST(Path, ReferenceMovesAtWeldingSpeed) {
  const Path path = Path::PaperDefault();
  const ReferenceState r = Reference(path, 0.0075, 60.0);  // on the arc
  EXPECT_NEAR(r.s_m, 0.45, 1e-15);
  EXPECT_EQ(r.segment, 1u);
  EXPECT_NEAR(r.omega_r_rad_s, 0.0075 / 0.25, 1e-15);
}

TEST(Path, RejectsBadSegments) {
  EXPECT_THROW(Path({}, {}), std::invalid_argument);
  EXPECT_THROW(Path({}, {LineSegment{-1.0}}), std::invalid_argument);
  EXPECT_THROW(Path({}, {ArcSegment{0.1, 0.0}}), std::invalid_argument);
  EXPECT_THROW(Path({}, {ArcSegment{0.0, 1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace wmr::model
