// Scenario files: loading, overrides, validation, and the slices the processes take.

#include "wmr/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace wmr::scenario {
namespace {

const std::string kScenarios = std::string(WMR_SOURCE_DIR) + "/scenarios/";

std::string ErrorFor(const std::vector<std::string>& overrides) {
  try {
    LoadScenario(kScenarios + "paper-controllable-sat.yaml", overrides);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioConfig, BadKeysAreClearErrors) {
  EXPECT_NE(ErrorFor({"controller.gains.kk=1"}).find("unknown key(s): controller.gains.kk"),
            std::string::npos);
  EXPECT_NE(ErrorFor({"controller.gains.q1=-1"}).find("controller.gains.q1: = '-1': must be >= 0"),
            std::string::npos);
  EXPECT_NE(ErrorFor({"controller.law=pid"}).find("controller.law: = 'pid': must be one of"),
            std::string::npos);
  EXPECT_NE(ErrorFor({"initial.l_m=0.5"}).find("initial.l_m = 0.5"), std::string::npos);
  EXPECT_NE(ErrorFor({"duration_s=.inf"}).find("duration_s: = '.inf': must be a finite number"),
            std::string::npos);
  EXPECT_NE(ErrorFor({"plant.max_substep_s=0.01"}).find("max_substep_s = 0.01"), std::string::npos);
  EXPECT_NE(ErrorFor({"duration_s=2e6"}).find("duration_s: = 2e+06: must be <= 1e6 s"),
            std::string::npos);
  EXPECT_EQ(ErrorFor({"duration_s=1e6"}), "");
}

// Found probing the fuzz target with seeds (scenario/fuzz): a 10^6 s period with a 10^6 s run
// passed every check and hung wmr-sim and wmr-plant in their first cycle (10^9 RK4 sub-steps).
TEST(ScenarioConfig, AControlPeriodLongerThanOneSecondIsRefused) {
  EXPECT_NE(ErrorFor({"control_period_s=1000000", "duration_s=1000000"})
                .find("control_period_s: = 1e+06: must be <= 1 s"),
            std::string::npos);
  EXPECT_EQ(ErrorFor({"control_period_s=1", "duration_s=10"}), "");
}

// The text of a scenario held in memory reads as the file it stands for (base:, robot:), and the
// files it names must be regular files: base: /dev/zero was read for ever.
TEST(ScenarioConfig, FromStringResolvesLikeTheFileAndReadsOnlyRegularFiles) {
  const std::string as_if = kScenarios + "in-memory.yaml";
  const Scenario s = LoadScenarioFromString(
      "base: base/paper.yaml\nname: in-memory\ncontroller: {law: fixed-torch}\n", as_if,
      {"duration_s=3"});
  EXPECT_EQ(s.name, "in-memory");
  EXPECT_EQ(s.duration_s, 3.0);
  EXPECT_EQ(s.plant.plant.robot.m_c_kg, LoadScenario(kScenarios + "paper-fixed-sat.yaml")
                                            .plant.plant.robot.m_c_kg);  // robot: from base/
  const auto error = [&](const std::string& text) {
    try {
      LoadScenarioFromString(text, as_if);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("base: /dev/zero\nname: x\n").find("/dev/zero: not a regular file"),
            std::string::npos);
  EXPECT_NE(error("base: base\nname: x\n").find("base: not a regular file"), std::string::npos);
  EXPECT_NE(error("base: " + std::string(5000, 'a') + "\nname: x\n")
                .find(": cannot use this file name: File name too long"),
            std::string::npos);
}

TEST(ScenarioConfig, MissingRobotParameterNamesTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "wmr_scenario_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "robot.yaml") << "b_m: 0.105\nr_m: 0.025\n";
  std::ofstream(dir / "s.yaml") << "base: " << kScenarios << "paper-controllable-sat.yaml\n"
                                << "robot: robot.yaml\n";
  try {
    LoadScenario((dir / "s.yaml").string());
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.yaml: d_m: missing (required)"), std::string::npos)
        << e.what();
  }
}

TEST(ScenarioConfig, NominalRobotNeedsEveryTable1Key) {
  EXPECT_NE(ErrorFor({"controller.nominal_robot={b_m: 0.105}"}).find("controller.nominal_robot"),
            std::string::npos);
  EXPECT_NE(ErrorFor({"controller.nominal_robot={b_m: 0.105}"}).find("missing (required)"),
            std::string::npos);
}

TEST(ScenarioSlices, ControllerTakesThePlantsRobotUnlessANominalOneIsGiven) {
  const Scenario own = LoadScenario(kScenarios + "paper-controllable-sat.yaml");
  EXPECT_FALSE(own.controller_nominal_robot.has_value());
  EXPECT_EQ(ControllerSliceOf(own).nominal_robot.params().m_c_kg, own.plant.plant.robot.m_c_kg);
  EXPECT_EQ(ControllerSliceOf(own).params.control_period_s, own.control_period_s);
  const Scenario off = LoadScenario(
      kScenarios + "paper-controllable-sat.yaml",
      {"controller.nominal_robot={b_m: 0.105, r_m: 0.025, d_m: 0.01, m_c_kg: 20.0, m_w_kg: 0.3, "
       "I_c_kg_m2: 0.2081, I_w_kg_m2: 3.75e-4, I_m_kg_m2: 4.96e-4}"});
  EXPECT_EQ(ControllerSliceOf(off).nominal_robot.params().m_c_kg, 20.0);
  EXPECT_EQ(off.plant.plant.robot.m_c_kg, own.plant.plant.robot.m_c_kg);
}

}  // namespace
}  // namespace wmr::scenario
