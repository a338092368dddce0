// The sweep file's validation, the grid and random expansions, and the thread pool's
// independence of the thread count.

#include "wmr/sim/sweep.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "wmr/config/yaml_reader.hpp"

namespace wmr::sim {
namespace {

const std::string kScenarios = std::string(WMR_SOURCE_DIR) + "/scenarios/";
// Read as if it were a file in the source tree's sweeps/ folder.
const std::string kSweepFile = std::string(WMR_SOURCE_DIR) + "/sweeps/test.yaml";

const std::string kGrid =
    "name: t\nscenario: ../scenarios/paper-controllable-sat.yaml\nmode: grid\nparameters:\n";

// The error of reading `yaml`, or "" when it reads.
std::string ErrorOf(const std::string& yaml) {
  try {
    LoadSweepSpecFromString(yaml, kSweepFile);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectError(const std::string& yaml, const std::string& fragment) {
  const std::string e = ErrorOf(yaml);
  ASSERT_FALSE(e.empty()) << "accepted:\n" << yaml;
  EXPECT_NE(e.find(kSweepFile), std::string::npos) << "no file named in: " << e;
  EXPECT_NE(e.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << e;
}

TEST(SweepSpec, ReadsTheShippedSweeps) {
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(WMR_SOURCE_DIR) + "/sweeps")) {
    SCOPED_TRACE(entry.path());
    const SweepSpec s = LoadSweepSpec(entry.path().string());
    EXPECT_FALSE(ExpandSweep(s).empty());
  }
}

TEST(SweepSpec, ValidationErrorsNameTheFileAndTheKey) {
  const std::string k1 = "  - {key: controller.gains.k1, scale: [0.25, 4], count: 3}\n";
  ASSERT_EQ(ErrorOf(kGrid + k1), "");
  ExpectError(kGrid + k1 + "colour: red\n", "unknown key(s): colour");
  ExpectError(kGrid + "  - {key: controller.gains.k1, scale: [0.25, 4], count: 3, step: 1}\n",
              "unknown key(s): parameters[0].step");
  ExpectError(kGrid + "  - {key: controller.gains.k1, scale: [4, 0.25], count: 3}\n",
              "parameters[0].scale: = [4, 0.25]: the first bound must not exceed the second");
  ExpectError(kGrid + "  - {key: controller.gains.k1, scale: [.nan, 4], count: 3}\n",
              "parameters[0].scale");
  ExpectError(kGrid + "  - {key: controller.gains.k1, range: [0, .inf], count: 3}\n",
              "parameters[0].range");
  ExpectError(kGrid + "  - {key: controller.gains.k1, range: [0, 1], count: 3}\n",
              "parameters[0].range: = [0, 1]: must be > 0 (a log spacing");
  ExpectError(kGrid + "  - {key: controller.gains.k1, scale: [0.25, 4]}\n",
              "parameters[0].count: = 0: must be 1..10000");
  ExpectError(
      kGrid + "  - {key: controller.gains.k1, scale: [0.25, 4], count: 3, spacing: cubic}\n",
      "parameters[0].spacing: = 'cubic': must be one of log, linear");
  ExpectError(
      kGrid + "  - {key: controller.gains.k1, scale: [0.25, 4], values: [1], count: 3}\n",
      "parameters[0].key: = 'controller.gains.k1': give exactly one of scale, range, values");
  ExpectError(kGrid + "  - {key: controller.gains.k9, scale: [0.25, 4], count: 3}\n",
              "parameters[0].scale: the scenario has no number at controller.gains.k9");
  ExpectError(kGrid + k1 + k1, "parameters[1].key: = 'controller.gains.k1': swept twice");
  ExpectError(kGrid + "  - {key: controller.switching, values: []}\n",
              "parameters[0].values: = []: must be a non-empty list");
  ExpectError(kGrid, "parameters: = (nothing): must be a list");
  ExpectError(
      "name: t\nscenario: ../scenarios/paper-controllable-sat.yaml\nmode: random\n"
      "samples: 10\nparameters:\n" +
          k1,
      "seed: missing (required in random mode)");
  ExpectError(
      "name: t\nscenario: ../scenarios/paper-controllable-sat.yaml\nmode: random\n"
      "seed: 1\nsamples: 0\nparameters:\n" +
          k1,
      "samples: = 0");
  ExpectError("name: t\nscenario: ../scenarios/none.yaml\nmode: grid\nparameters:\n" + k1,
              "scenario: = '../scenarios/none.yaml'");
  ExpectError(
      "name: t\nscenario: ../scenarios/paper-controllable-sat.yaml\nmode: maybe\n"
      "parameters:\n" +
          k1,
      "mode: = 'maybe': must be one of grid, random");
}

// A value the scenario itself rejects stops the sweep before any run, naming the sweep file, the
// run and its assignments, and the scenario's own complaint.
TEST(SweepSpec, AValueTheScenarioRejectsIsAnErrorBeforeAnyRun) {
  const SweepSpec s = LoadSweepSpecFromString(
      kGrid + "  - {key: controller.gains.k1, range: [-1, 1], count: 2, spacing: linear}\n",
      kSweepFile);
  try {
    RunSweep(s, 1);
    FAIL() << "a negative gain ran";
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(kSweepFile + ": run 0 (controller.gains.k1=-1)"), std::string::npos) << m;
    EXPECT_NE(m.find("gains.k1"), std::string::npos) << m;
  }
  const SweepSpec sw = LoadSweepSpecFromString(
      kGrid + "  - {key: controller.switching, values: [sat, smooth]}\n", kSweepFile);
  EXPECT_THROW(RunSweep(sw, 1), config::ConfigError);
}

TEST(SweepExpand, GridIsEveryCombinationLastFastestWithExactEnds) {
  const SweepSpec s = LoadSweepSpecFromString(
      kGrid +
          "  - {key: controller.gains.k1, scale: [0.25, 4], count: 5}\n"
          "  - {key: controller.switching, values: [sat, sgn]}\n"
          "  - {key: controller.boundary_layer, range: [0.05, 0.2], count: 4, spacing: linear}\n",
      kSweepFile);
  const auto points = ExpandSweep(s);
  ASSERT_EQ(points.size(), 5u * 2u * 4u);
  EXPECT_EQ(points[0], (std::vector<std::string>{"0.4625", "sat", "0.05"}));
  EXPECT_EQ(points[1], (std::vector<std::string>{"0.4625", "sat", "0.1"}));
  EXPECT_EQ(points[4], (std::vector<std::string>{"0.4625", "sgn", "0.05"}));
  // The middle of a symmetric log scale is the scenario's own k1 (1.85) exactly, the ends are
  // 0.25 and 4 times it.
  EXPECT_EQ(points[2 * 8][0], "1.85");
  EXPECT_EQ(points[4 * 8 + 7], (std::vector<std::string>{"7.4", "sgn", "0.2"}));
  // Log spacing: a constant ratio between neighbours.
  const double r1 = std::stod(points[8][0]) / std::stod(points[0][0]);
  const double r2 = std::stod(points[24][0]) / std::stod(points[16][0]);
  EXPECT_NEAR(r1, 2.0, 1e-12);
  EXPECT_NEAR(r2, 2.0, 1e-12);
}

// Two files with the same seed, count and ranges draw the same factor for their j-th parameter
// whatever the key; another seed draws others; every factor is inside the range.
TEST(SweepExpand, RandomDrawsArePairedBySeedAndPosition) {
  const auto spec = [](const std::string& scenario, const std::string& third, int seed) {
    return LoadSweepSpecFromString(
        "name: t\nscenario: ../scenarios/" + scenario +
            "\nmode: random\nsamples: 50\nseed: " + std::to_string(seed) +
            "\nparameters:\n"
            "  - {key: controller.gains.k1, scale: [0.25, 4]}\n"
            "  - {key: controller.gains." +
            third + ", scale: [0.25, 4]}\n",
        kSweepFile);
  };
  const SweepSpec c = spec("paper-controllable-sat.yaml", "k22", 7);
  const SweepSpec f = spec("fixed-e2-sat.yaml", "k4", 7);
  const SweepSpec other = spec("fixed-e2-sat.yaml", "k4", 8);
  const auto pc = ExpandSweep(c);
  const auto pf = ExpandSweep(f);
  const auto po = ExpandSweep(other);
  ASSERT_EQ(pc.size(), 50u);
  int differ = 0;
  for (std::size_t i = 0; i < pc.size(); ++i) {
    const double fc1 = std::stod(pc[i][0]) / 1.85, ff1 = std::stod(pf[i][0]) / 0.5;
    const double fc2 = std::stod(pc[i][1]) / 2.0, ff2 = std::stod(pf[i][1]) / 16.0;
    EXPECT_NEAR(fc1, ff1, 1e-12 * fc1);
    EXPECT_NEAR(fc2, ff2, 1e-12 * fc2);
    EXPECT_GE(fc1, 0.25);
    EXPECT_LE(fc1, 4.0);
    differ += po[i][1] != pf[i][1] ? 1 : 0;
  }
  EXPECT_EQ(differ, 50);
  EXPECT_EQ(ExpandSweep(c), pc);  // a pure function of the file
}

// The table is the same byte for byte on 1, 2 and 3 threads (a 2 x 3 grid of 20 s runs).
TEST(SweepRun, TableDoesNotDependOnTheThreadCount) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("wmr_sweep_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "short.yaml")
        << "base: " << kScenarios << "paper-controllable-sat.yaml\nduration_s: 20\n";
  }
  const SweepSpec s = LoadSweepSpecFromString(
      "name: t\nscenario: short.yaml\nmode: grid\nparameters:\n"
      "  - {key: controller.gains.k1, scale: [0.25, 4], count: 2}\n"
      "  - {key: controller.gains.k22, scale: [0.25, 4], count: 3}\n",
      (dir / "t.yaml").string());
  std::string tables[3];
  for (unsigned threads = 1; threads <= 3; ++threads) {
    std::ostringstream out;
    WriteSweepCsv(out, RunSweep(s, threads));
    tables[threads - 1] = out.str();
  }
  std::filesystem::remove_all(dir);
  EXPECT_EQ(std::count(tables[0].begin(), tables[0].end(), '\n'), 7);
  EXPECT_EQ(tables[0], tables[1]);
  EXPECT_EQ(tables[0], tables[2]);
  // Different gains gave different runs (the table is not one run repeated).
  std::istringstream lines(tables[0]);
  std::string header, a, b;
  std::getline(lines, header);
  std::getline(lines, a);
  std::getline(lines, b);
  const auto figures = [](const std::string& row) {  // after run, k1, k22
    std::size_t at = 0;
    for (int i = 0; i < 3; ++i) at = row.find(',', at) + 1;
    return row.substr(at);
  };
  EXPECT_NE(figures(a), figures(b));
}

}  // namespace
}  // namespace wmr::sim
