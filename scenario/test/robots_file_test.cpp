// The robots file (fleet_mode: instances): what a plant or controller serving several robots
// reads. Every bad entry is an error naming the file, the entry and the key.

#include "wmr/scenario/robots_file.hpp"

#include <gtest/gtest.h>

#include "wmr/config/yaml_reader.hpp"

namespace wmr::scenario {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseRobotsFile(yaml, "/run/x/plant.robots.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RobotsFile, ReadsEveryEntryInOrder) {
  const std::vector<RobotEntry> r = ParseRobotsFile(
      "robots:\n"
      "  - robot_id: 3\n"
      "    scenario: /abs/a.yaml\n"
      "    set: [duration_s=20, disturbance.seed=7]\n"
      "  - robot_id: 1\n"
      "    scenario: ../b.yaml\n",
      "/run/x/plant.robots.yaml");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].robot_id, 3);
  EXPECT_EQ(r[0].scenario, "/abs/a.yaml");
  EXPECT_EQ(r[0].set, (std::vector<std::string>{"duration_s=20", "disturbance.seed=7"}));
  EXPECT_EQ(r[1].robot_id, 1);
  EXPECT_EQ(r[1].scenario, "/run/b.yaml");  // relative to the robots file's folder
  EXPECT_TRUE(r[1].set.empty());
}

TEST(RobotsFile, BadEntriesAreClearErrors) {
  const std::string f = "/run/x/plant.robots.yaml";
  EXPECT_EQ(ErrorOf("[1, 2]").rfind(f + ": ", 0), 0u);  // the config reader's: not a map
  EXPECT_NE(ErrorOf("[1, 2]").find("map"), std::string::npos);
  EXPECT_NE(ErrorOf("robot: []").find("robots: missing"), std::string::npos);
  EXPECT_NE(ErrorOf("robots: []").find("name at least one robot"), std::string::npos);
  EXPECT_NE(ErrorOf("robots: [3]").find("robots[0]: must be a map"), std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{scenario: a.yaml}]").find("robot_id: missing"), std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{robot_id: 70000, scenario: a.yaml}]").find("must be 0..65535"),
            std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{robot_id: -1, scenario: a.yaml}]").find("whole number"),
            std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{robot_id: 2, scenario: a.yaml}, {robot_id: 2, scenario: b.yaml}]")
                .find("robots[1].robot_id: = 2: named twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{robot_id: 2}]").find("scenario: missing"), std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{robot_id: 2, scenario: a.yaml, set: x=1}]")
                .find("robots[0].set: must be a list"),
            std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{robot_id: 2, scenario: a.yaml, set: [seed]}]")
                .find("robots[0].set[0]: 'seed': expected key.path=value"),
            std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{robot_id: 2, scenario: a.yaml, port: 3}]").find("port"),
            std::string::npos);
  EXPECT_NE(ErrorOf("robots: [{robot_id: 2, scenario: a.yaml}]\nmode: x").find("mode"),
            std::string::npos);
}

TEST(RobotsFile, AnUnreadableFileIsAnError) {
  try {
    LoadRobotsFile("/nonexistent/robots.yaml");
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robots.yaml: cannot read"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace wmr::scenario
