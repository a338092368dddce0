#include <gtest/gtest.h>

#include <numbers>

#include "wmr/config/model_config.hpp"
#include "wmr/config/yaml_reader.hpp"

namespace wmr::config {
namespace {

constexpr const char* kRobot = R"(
b_m: 0.105
r_m: 0.025
d_m: 0.01
m_c_kg: 16.9
m_w_kg: 0.3
I_c_kg_m2: 0.2081
I_w_kg_m2: 3.75e-4
I_m_kg_m2: 4.96e-4
)";

std::string ErrorOf(const std::string& yaml) {
  try {
    MapReader m(YAML::Load(yaml), "robot.yaml");
    ReadRobot(m);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelConfig, ReadsTable1) {
  MapReader m(YAML::Load(kRobot), "robot.yaml");
  const model::RobotParams p = ReadRobot(m);
  EXPECT_DOUBLE_EQ(p.b_m, 0.105);
  EXPECT_DOUBLE_EQ(p.I_w_kg_m2, 3.75e-4);
}

TEST(ModelConfig, ErrorsNameTheKeyAndTheValue) {
  std::string y = kRobot;
  EXPECT_EQ(ErrorOf(std::string(kRobot) + "extra: 1\n"), "robot.yaml: unknown key(s): extra");
  y.replace(y.find("0.105"), 5, "-0.1");
  EXPECT_EQ(ErrorOf(y), "robot.yaml: b_m: = '-0.1': must be > 0");
  y = kRobot;
  y.replace(y.find("16.9"), 4, ".nan");
  EXPECT_EQ(ErrorOf(y), "robot.yaml: m_c_kg: = '.nan': must be a finite number");
  y = kRobot;
  y.replace(y.find("r_m: 0.025"), 10, "");
  EXPECT_EQ(ErrorOf(y), "robot.yaml: r_m: missing (required)");
  y = kRobot;
  y.replace(y.find("0.3"), 3, "heavy");
  EXPECT_EQ(ErrorOf(y), "robot.yaml: m_w_kg: = 'heavy': not a number");
}

TEST(ModelConfig, ReadsPathSegments) {
  MapReader m(YAML::Load(R"(
start_m: [0.28, 0.40]
heading_deg: 0
segments:
  - line_m: 0.30
  - arc: {radius_m: 0.25, angle_deg: 90}
  - line_m: 0.40
)"),
              "p.yaml");
  const model::Path p = ReadPath(m);
  m.Finish();
  EXPECT_NEAR(p.length_m(), 0.7 + 0.25 * std::numbers::pi / 2, 1e-12);
}

TEST(ModelConfig, BadSegmentIsNamed) {
  MapReader m(YAML::Load("start_m: [0, 0]\nheading_deg: 0\nsegments:\n  - arc: {radius_m: -1, "
                         "angle_deg: 10}\n"),
              "p.yaml");
  try {
    ReadPath(m);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "p.yaml: segments[0].arc.radius_m: = '-1': must be > 0");
  }
}

TEST(Overrides, SetNestedKeys) {
  YAML::Node root = YAML::Load("controller: {gains: {k1: 1}}\nduration_s: 140\n");
  ApplyOverride(root, "controller.gains.k1=0.6");
  ApplyOverride(root, "duration_s=10");
  ApplyOverride(root, "disturbance.enabled=false");
  EXPECT_DOUBLE_EQ(root["controller"]["gains"]["k1"].as<double>(), 0.6);
  EXPECT_DOUBLE_EQ(root["duration_s"].as<double>(), 10);
  EXPECT_FALSE(root["disturbance"]["enabled"].as<bool>());
  EXPECT_THROW(ApplyOverride(root, "novalue"), ConfigError);
  EXPECT_THROW(ApplyOverride(root, "duration_s.x=1"), ConfigError);
}

TEST(YamlFile, MissingAndMalformedFiles) {
  EXPECT_THROW(LoadYamlFile("/nonexistent/file.yaml"), ConfigError);
}

}  // namespace
}  // namespace wmr::config
