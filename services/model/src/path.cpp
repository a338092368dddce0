#include "wmr/model/path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "wmr/model/validate.hpp"

namespace wmr::model {
namespace {

double SegmentLength(const PathSegment& seg) {
  if (const auto* line = std::get_if<LineSegment>(&seg)) return line->length_m;
  const auto& arc = std::get<ArcSegment>(seg);
  return arc.radius_m * std::abs(arc.angle_rad);
}

// Pose and curvature at distance u into a segment that starts at `p0`.
PathPoint Advance(const Pose2& p0, const PathSegment& seg, double u) {
  const double c = std::cos(p0.phi_rad);
  const double s = std::sin(p0.phi_rad);
  if (std::holds_alternative<LineSegment>(seg)) {
    return {{p0.x_m + u * c, p0.y_m + u * s, p0.phi_rad}, 0.0, 0};
  }
  const auto& arc = std::get<ArcSegment>(seg);
  const double kappa = std::copysign(1.0 / arc.radius_m, arc.angle_rad);
  const double dphi = kappa * u;
  // Chord form, exact for any turn: x = x0 + (sin(φ0+Δφ) − sin φ0)/κ, y = y0 − (cos(φ0+Δφ) − cos
  // φ0)/κ.
  const double phi = p0.phi_rad + dphi;
  return {
      {p0.x_m + (std::sin(phi) - s) / kappa, p0.y_m - (std::cos(phi) - c) / kappa, phi}, kappa, 0};
}

}  // namespace

Path::Path(const Pose2& start, std::vector<PathSegment> segments) : segments_(std::move(segments)) {
  RequireFinite("path.start.x_m", start.x_m);
  RequireFinite("path.start.y_m", start.y_m);
  RequireFinite("path.start.heading", start.phi_rad);
  if (segments_.empty()) throw std::invalid_argument("path.segments: at least one segment needed");
  starts_.push_back(start);
  cumulative_.push_back(0.0);
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const std::string name = "path.segments[" + std::to_string(i) + "]";
    if (const auto* line = std::get_if<LineSegment>(&segments_[i])) {
      RequirePositive(name + ".line.length_m", line->length_m);
    } else {
      const auto& arc = std::get<ArcSegment>(segments_[i]);
      RequirePositive(name + ".arc.radius_m", arc.radius_m);
      RequireFinite(name + ".arc.angle", arc.angle_rad);
      if (arc.angle_rad == 0.0) throw std::invalid_argument(name + ".arc.angle = 0: must be != 0");
    }
    const double len = SegmentLength(segments_[i]);
    starts_.push_back(Advance(starts_.back(), segments_[i], len).pose);
    cumulative_.push_back(cumulative_.back() + len);
  }
}

PathPoint Path::At(double s) const {
  if (!(s > 0.0)) {
    PathPoint p = Advance(starts_.front(), segments_.front(), 0.0);
    p.segment = 0;
    return p;
  }
  if (s >= cumulative_.back()) {
    PathPoint p = Advance(starts_.back(), LineSegment{1.0}, s - cumulative_.back());
    p.segment = segments_.size();  // the straight continuation past the table
    return p;
  }
  // Segment i holds [cumulative_[i], cumulative_[i+1]).
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const auto i = static_cast<std::size_t>(it - cumulative_.begin()) - 1;
  PathPoint p = Advance(starts_[i], segments_[i], s - cumulative_[i]);
  p.segment = i;
  return p;
}

std::vector<double> Path::JointArcLengths() const {
  return {cumulative_.begin() + 1, cumulative_.end() - 1};
}

Path Path::PaperDefault() {
  return Path({0.28, 0.40, 0.0},
              {LineSegment{0.30}, ArcSegment{0.25, std::numbers::pi / 2.0}, LineSegment{0.40}});
}

ReferenceState Reference(const Path& path, double nu_r, double t) {
  const double s = nu_r * t;
  const PathPoint p = path.At(s);
  return {p.pose, nu_r * p.curvature_1_m, s, p.segment};
}

}  // namespace wmr::model
