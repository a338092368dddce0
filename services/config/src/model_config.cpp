#include "wmr/config/model_config.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

namespace wmr::config {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

model::RobotParams ReadRobot(MapReader& m) {
  model::RobotParams p;
  p.b_m = m.Positive("b_m");
  p.r_m = m.Positive("r_m");
  p.d_m = m.NonNegative("d_m");
  p.m_c_kg = m.Positive("m_c_kg");
  p.m_w_kg = m.Positive("m_w_kg");
  p.I_c_kg_m2 = m.Positive("I_c_kg_m2");
  p.I_w_kg_m2 = m.Positive("I_w_kg_m2");
  p.I_m_kg_m2 = m.Positive("I_m_kg_m2");
  m.Finish();
  return p;
}

model::RobotParams ReadRobotEntry(MapReader& parent, const std::string& key,
                                  const std::string& base_dir) {
  if (parent.HasMap(key)) {
    MapReader robot = parent.Map(key);
    return ReadRobot(robot);
  }
  const std::filesystem::path file = std::filesystem::path(base_dir) / parent.String(key);
  MapReader robot(LoadYamlFile(file.string()), file.string());
  return ReadRobot(robot);
}

model::TorchParams ReadTorch(MapReader& m) {
  model::TorchParams t;
  t.l_min_m = m.NonNegative("l_min_m");
  t.l_max_m = m.Positive("l_max_m");
  t.max_rate_m_s = m.Positive("max_rate_m_s");
  m.Finish();
  Checked(m, "torch", [&] {
    model::Validate(t);
    return 0;
  });
  return t;
}

model::Path ReadPath(MapReader& m) {
  const std::vector<double> start = m.Numbers("start_m", 2);
  const double heading = m.Number("heading_deg") * kDeg;
  std::vector<model::PathSegment> segments;
  for (MapReader& seg : m.MapList("segments")) {
    if (seg.Has("line_m")) {
      segments.push_back(model::LineSegment{seg.Positive("line_m")});
    } else if (seg.Has("arc")) {
      MapReader arc = seg.Map("arc");
      const double radius = arc.Positive("radius_m");
      const double angle = arc.Number("angle_deg") * kDeg;
      if (angle == 0.0) arc.Fail("angle_deg", "= 0: must be != 0");
      arc.Finish();
      segments.push_back(model::ArcSegment{radius, angle});
    } else {
      seg.Fail("", "each segment needs line_m or arc");
    }
    seg.Finish();
  }
  return Checked(m, "path", [&] { return model::Path({start[0], start[1], heading}, segments); });
}

model::DisturbanceParams ReadDisturbance(MapReader& m) {
  model::DisturbanceParams d;
  d.enabled = m.Bool("enabled", d.enabled);
  d.stddev = m.NonNegative("stddev", d.stddev);
  d.bound = m.NonNegative("bound", d.bound);
  d.seed = m.Unsigned("seed", d.seed);
  m.Finish();
  return d;
}

model::PotentiometerParams ReadPotentiometer(MapReader& m) {
  model::PotentiometerParams p;
  p.roller_radius_m = m.NonNegative("roller_radius_m", p.roller_radius_m);
  p.linear_full_scale_m = m.Positive("linear_full_scale_m", p.linear_full_scale_m);
  p.angle_full_scale_rad = m.Positive("angle_full_scale_deg", p.angle_full_scale_rad / kDeg) * kDeg;
  const double bits = m.Positive("adc_bits", p.adc_bits);
  // Range first: converting a double outside int's range is undefined behaviour.
  if (bits > 16 || bits != std::floor(bits)) m.Fail("adc_bits", "must be a whole number 1..16");
  p.adc_bits = static_cast<int>(bits);
  m.Finish();
  return p;
}

}  // namespace wmr::config
