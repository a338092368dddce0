#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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

TEST(ModelConfig, AdcBitsIsAWholeNumberOneToSixteen) {
  auto error_of = [](const std::string& bits) -> std::string {
    try {
      MapReader m(YAML::Load("adc_bits: " + bits + "\n"), "pot.yaml");
      return "read " + std::to_string(ReadPotentiometer(m).adc_bits);
    } catch (const ConfigError& e) {
      return e.what();
    }
  };
  EXPECT_EQ(error_of("12"), "read 12");
  EXPECT_EQ(error_of("16"), "read 16");
  EXPECT_EQ(error_of("1"), "read 1");
  const std::string whole = "pot.yaml: adc_bits: must be a whole number 1..16";
  EXPECT_EQ(error_of("17"), whole);
  EXPECT_EQ(error_of("10.5"), whole);
  // Found by the scenario fuzzer: a value beyond int's range was converted to int before the
  // range check, which is undefined behaviour (UBSan: float-cast-overflow).
  EXPECT_EQ(error_of("1e63"), whole);
  EXPECT_EQ(error_of("0"), "pot.yaml: adc_bits: = '0': must be > 0");
  EXPECT_EQ(error_of(".inf"), "pot.yaml: adc_bits: = '.inf': must be a finite number");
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

// The message each bad file gets: thrown as ConfigError, naming the file and what is wrong.
std::string LoadError(const std::string& path) {
  try {
    LoadYamlFile(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string BaseError(const std::string& path) {
  try {
    LoadYamlWithBase(path, {});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlFile, MissingAndMalformedFiles) {
  const std::filesystem::path dir = ::testing::TempDir();
  const auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  };
  struct Case {
    std::string path, words;
  };
  const Case cases[] = {
      {"/nonexistent/file.yaml", "cannot open the file"},
      {write("not_yaml.yaml", "a: [1, 2\nb: {\n"), "not valid YAML"},
      {write("a_list.yaml", "- 1\n- 2\n"), "the top level must be a map"},
      {write("a_scalar.yaml", "42\n"), "the top level must be a map"},
      {write("empty.yaml", ""), "the top level must be a map"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path);
    const std::string e = LoadError(c.path);
    EXPECT_NE(e.find(c.words), std::string::npos) << e;
    EXPECT_NE(e.find(c.path), std::string::npos) << e;  // names the file
  }
  // base: files that name each other.
  const std::string a = write("cycle_a.yaml", "base: cycle_b.yaml\nx: 1\n");
  write("cycle_b.yaml", "base: cycle_a.yaml\ny: 2\n");
  EXPECT_NE(BaseError(a).find("base files form a cycle"), std::string::npos) << BaseError(a);
  const std::string self = write("cycle_self.yaml", "base: cycle_self.yaml\n");
  EXPECT_NE(BaseError(self).find("base files form a cycle"), std::string::npos);
  const std::string bad_base = write("bad_base.yaml", "base: [a, b]\n");
  EXPECT_NE(BaseError(bad_base).find("base: must be a file name"), std::string::npos);
}

std::string ParseError(const std::string& text) {
  try {
    ParseYaml(text, "in.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Found by the scenario and session fuzz targets (scenario/fuzz, launcher/fuzz): yaml-cpp takes
// any byte; a name holding a NUL or a byte that is not UTF-8 came back changed from the launcher's
// DIR/session.yaml (and a NUL cuts a file name). Each is an error naming the line and column.
TEST(YamlText, OnlyUtf8OfPrintableCharacters) {
  struct Case {
    std::string text, words;
  };
  const Case cases[] = {
      {std::string("a: 1\nname: x") + '\0' + "y\n", "line 2, column 8: control character U+0000"},
      {"a: 1\nb: \"\xF2\xF2\"\n", "line 2, column 5: byte 0xF2 is not UTF-8"},
      {"a: \xC0\xAF\n", "line 1, column 4: byte 0xC0 is not UTF-8"},      // overlong '/'
      {"a: \xED\xA0\x80\n", "line 1, column 4: byte 0xED is not UTF-8"},  // a surrogate
      {"a: \xE2\x82\n", "byte 0xE2 is not UTF-8"},                        // cut short
      {"a: \x1B[0m\n", "control character U+001B"},
      {"a: \xC2\x85\xC2\x9F\n", "line 1, column 6: control character U+009F"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.words);
    const std::string e = ParseError(c.text);
    EXPECT_EQ(e.rfind("in.yaml: line ", 0), 0u) << e;
    EXPECT_NE(e.find(c.words), std::string::npos) << e;
  }
  // Tabs, CR LF, a BOM and characters outside ASCII are text.
  const YAML::Node ok = ParseYaml(
      "\xEF\xBB\xBF"
      "a: \"15\xC2\xB0\t\xF0\x9F\x94\xA5\"\r\nb: 1\r\n",
      "ok.yaml");
  EXPECT_EQ(ok["a"].as<std::string>(), "15\xC2\xB0\t\xF0\x9F\x94\xA5");
}

// Found fuzzing the scenario reader: a list or a map as a key threw yaml-cpp's BadConversion,
// which nothing caught as a configuration error.
TEST(YamlText, AKeyThatIsNotANameIsAConfigError) {
  MapReader top(ParseYaml("a: 1\n? [complex, key]\n: 2\n", "keys.yaml"), "keys.yaml");
  top.Number("a");
  try {
    top.Finish();
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "keys.yaml: top level: a key must be a name, got [complex, key]");
  }
  const std::filesystem::path dir = ::testing::TempDir();
  std::ofstream(dir / "keys_base.yaml") << "a: {b: 1}\n";
  try {
    ParseYamlWithBase("base: keys_base.yaml\na: {? {x: 1} : 2}\n", (dir / "keys.yaml").string());
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("keys.yaml: a key must be a name, got {x: 1}"),
              std::string::npos)
        << e.what();
  }
}

// Text held in memory reads as the file it stands for: base: and file keys from its folder.
TEST(YamlText, ParseWithBaseResolvesAgainstTheNamedFile) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "in_memory";
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "base.yaml") << "x: 1\nrobot: robot.yaml\n";
  const YAML::Node n = ParseYamlWithBase("base: sub/base.yaml\ny: 2\n",
                                         (dir / "never-written.yaml").string(), {"robot"});
  EXPECT_EQ(n["x"].as<int>(), 1);
  EXPECT_EQ(n["y"].as<int>(), 2);
  EXPECT_EQ(n["robot"].as<std::string>(), (dir / "sub" / "robot.yaml").string());
  EXPECT_FALSE(n["base"]);
  // The named file itself as its base is a cycle.
  EXPECT_THROW(
      ParseYamlWithBase("base: never-written.yaml\n", (dir / "never-written.yaml").string()),
      ConfigError);
}

// "list[].key": the key of every map in a list, relative to the file that holds the list (a
// base file's entries to the base file), absolute names and other entries left alone.
TEST(YamlText, FileKeysInAListOfMaps) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "list_keys";
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "base.yaml") << "robots: [{id: 1, scenario: s1.yaml}]\n";
  const YAML::Node from_base = ParseYamlWithBase(
      "base: sub/base.yaml\n", (dir / "top.yaml").string(), {"robots[].scenario"});
  EXPECT_EQ(from_base["robots"][0]["scenario"].as<std::string>(),
            (dir / "sub" / "s1.yaml").string());
  const YAML::Node own = ParseYamlWithBase(
      "base: sub/base.yaml\nrobots: [{id: 2, scenario: s2.yaml}, {id: 3}, 4, "
      "{id: 5, scenario: /abs/s5.yaml}]\n",
      (dir / "top.yaml").string(), {"robots[].scenario"});
  ASSERT_EQ(own["robots"].size(), 4u);  // a list replaces the base's
  EXPECT_EQ(own["robots"][0]["scenario"].as<std::string>(), (dir / "s2.yaml").string());
  EXPECT_FALSE(own["robots"][1]["scenario"]);
  EXPECT_EQ(own["robots"][2].as<int>(), 4);
  EXPECT_EQ(own["robots"][3]["scenario"].as<std::string>(), "/abs/s5.yaml");
}

}  // namespace
}  // namespace wmr::config
