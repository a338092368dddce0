// wmr-verdict: checks the paper's claims against the summaries in OUT_DIR/<scenario>/summary.json
// (and claim (ii) against the gain sweeps in OUT_DIR/sweeps/<name>/sweep.json) and writes
// OUT_DIR/verdict.md and OUT_DIR/verdict.json. Exit 0 when every claim came out as expected, 1
// otherwise.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "wmr/app/exit_code.hpp"
#include "wmr/sim/verdict.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wmr-verdict: check the paper's claims against OUT_DIR/<scenario>/summary.json"};
  std::string out_dir;
  app.add_option("OUT_DIR", out_dir, "folder holding one sub-folder per scenario run")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    std::map<std::string, nlohmann::json> summaries;
    for (const auto& entry : std::filesystem::directory_iterator(out_dir)) {
      const auto file = entry.path() / "summary.json";
      if (!entry.is_directory() || !std::filesystem::exists(file)) continue;
      std::ifstream in(file);
      summaries[entry.path().filename().string()] = nlohmann::json::parse(in);
    }
    // The gain sweeps of claim (ii): OUT_DIR/sweeps/<name>/sweep.json.
    std::map<std::string, nlohmann::json> sweeps;
    const auto sweep_dir = std::filesystem::path(out_dir) / "sweeps";
    if (std::filesystem::is_directory(sweep_dir)) {
      for (const auto& entry : std::filesystem::directory_iterator(sweep_dir)) {
        const auto file = entry.path() / "sweep.json";
        if (!entry.is_directory() || !std::filesystem::exists(file)) continue;
        std::ifstream in(file);
        sweeps[entry.path().filename().string()] = nlohmann::json::parse(in);
      }
    }
    auto checks = wmr::sim::CheckPaperClaims(summaries);
    checks.push_back(wmr::sim::CheckSensitivityClaim(sweeps));
    const std::string md = wmr::sim::VerdictMarkdown(checks);
    nlohmann::json j = nlohmann::json::array();
    bool all = true;
    for (const auto& c : checks) {
      all = all && c.ok;
      j.push_back({{"id", c.id},
                   {"claim", c.claim},
                   {"measured", c.measured},
                   {"outcome", c.outcome},
                   {"as_expected", c.ok}});
    }
    std::ofstream(std::filesystem::path(out_dir) / "verdict.md") << md;
    std::ofstream(std::filesystem::path(out_dir) / "verdict.json")
        << nlohmann::json{{"pass", all}, {"checks", j}}.dump(2) << "\n";
    std::cout << md;
    return all ? wmr::app::ToInt(wmr::app::ExitCode::kOk)
               : wmr::app::ToInt(wmr::app::ExitCode::kError);
  } catch (const std::exception& e) {
    std::cerr << "wmr-verdict: " << e.what() << "\n";
    return wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
  }
}
