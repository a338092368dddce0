#pragma once
// Seam paths as tables of straight lines and circular arcs with continuous tangent, and the
// reference point R of (17) that moves along them at the welding speed ν_r.

#include <cstddef>
#include <variant>
#include <vector>

#include "wmr/model/geometry.hpp"

namespace wmr::model {

struct LineSegment {
  double length_m{0.0};
};

/// A circular arc; angle_rad > 0 turns left (counter-clockwise), < 0 turns right.
struct ArcSegment {
  double radius_m{0.0};
  double angle_rad{0.0};
};

using PathSegment = std::variant<LineSegment, ArcSegment>;

/// A point of the path: pose of the tangent and signed curvature κ [1/m].
struct PathPoint {
  Pose2 pose;
  double curvature_1_m{0.0};
  std::size_t segment{0};
};

/// A path of segments joined with continuous tangent. Immutable after construction.
class Path {
 public:
  /// Throws std::invalid_argument if there are no segments, a length or radius is not positive
  /// and finite, or an arc angle is zero or non-finite.
  Path(const Pose2& start, std::vector<PathSegment> segments);

  /// The point at arc length s [m]. Before 0 the start is returned; past the end the path
  /// continues straight along the final tangent (curvature 0), so a run may outlast the table.
  PathPoint At(double s_m) const;

  double length_m() const { return cumulative_.back(); }
  const std::vector<PathSegment>& segments() const { return segments_; }
  /// Arc lengths at which one segment joins the next (not 0, not the end).
  std::vector<double> JointArcLengths() const;
  const Pose2& start() const { return starts_.front(); }

  /// The default path of MODEL.md: from (0.28, 0.40) heading +x, 0.30 m straight, a 90° left
  /// arc of radius 0.25 m, then 0.40 m straight (a 140 s run at 7.5 mm/s covers 1.05 m).
  static Path PaperDefault();

 private:
  std::vector<PathSegment> segments_;
  std::vector<Pose2> starts_;       // pose at the start of each segment, plus the end pose
  std::vector<double> cumulative_;  // arc length at the start of each segment, plus the total
};

/// The reference point (17) at time t for a path travelled at ν_r from arc length 0.
/// At a line-arc joint ω_r steps and ω̇_r is an impulse; ω̇_r is taken as 0 everywhere.
struct ReferenceState {
  Pose2 pose;
  double omega_r_rad_s{0.0};
  double s_m{0.0};
  std::size_t segment{0};
};
ReferenceState Reference(const Path& path, double nu_r_m_s, double t_s);

}  // namespace wmr::model
