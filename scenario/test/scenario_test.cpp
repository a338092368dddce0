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
