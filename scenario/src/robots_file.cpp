#include "wmr/scenario/robots_file.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "wmr/config/yaml_reader.hpp"

namespace wmr::scenario {
namespace {

using config::ConfigError;
using config::MapReader;

// `set:` of one entry, taken off the node so that the rest is read strictly by MapReader.
std::vector<std::string> TakeSet(YAML::Node& entry, const std::string& where) {
  std::vector<std::string> out;
  const YAML::Node set = entry["set"];
  if (!set) return out;
  if (!set.IsSequence()) throw ConfigError(where + ": must be a list of key.path=value");
  for (std::size_t i = 0; i < set.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!set[i].IsScalar()) throw ConfigError(at + ": must be a string key.path=value");
    const std::string v = set[i].Scalar();
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ConfigError(at + ": '" + v + "': expected key.path=value");
    }
    out.push_back(v);
  }
  entry.remove("set");
  return out;
}

}  // namespace

std::vector<RobotEntry> ParseRobotsFile(std::string_view yaml, const std::string& file) {
  YAML::Node root = config::ParseYaml(yaml, file);
  if (!root.IsMap()) throw ConfigError(file + ": must be a map with the key robots");
  YAML::Node list = root["robots"];
  if (!list || !list.IsSequence()) {
    throw ConfigError(file + ": robots: missing or not a list of {robot_id, scenario, set}");
  }
  std::vector<std::vector<std::string>> sets;
  for (std::size_t i = 0; i < list.size(); ++i) {
    YAML::Node entry = list[i];
    const std::string where = file + ": robots[" + std::to_string(i) + "]";
    if (!entry.IsMap()) throw ConfigError(where + ": must be a map {robot_id, scenario, set}");
    sets.push_back(TakeSet(entry, where + ".set"));
  }
  MapReader top(root, file);
  std::vector<MapReader> entries = top.MapList("robots");
  if (entries.empty()) top.Fail("robots", "= []: name at least one robot");
  const std::filesystem::path folder = std::filesystem::path(file).parent_path();
  std::vector<RobotEntry> robots;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    MapReader& m = entries[i];
    RobotEntry r;
    if (!m.Has("robot_id")) m.Fail("robot_id", "missing (required): the robot's DDS key, 0..65535");
    const std::uint64_t id = m.Unsigned("robot_id", 0);
    if (id > 65535) m.Fail("robot_id", "= " + std::to_string(id) + ": must be 0..65535");
    r.robot_id = static_cast<std::uint16_t>(id);
    for (const RobotEntry& other : robots) {
      if (other.robot_id == r.robot_id) {
        m.Fail("robot_id", "= " + std::to_string(id) + ": named twice (robot ids are keys)");
      }
    }
    if (!m.Has("scenario")) m.Fail("scenario", "missing (required): the robot's scenario file");
    std::filesystem::path scenario(m.String("scenario"));
    if (scenario.empty()) m.Fail("scenario", "= '': name the robot's scenario file");
    if (scenario.is_relative()) scenario = folder / scenario;
    r.scenario = scenario.lexically_normal().string();
    r.set = std::move(sets[i]);
    m.Finish();
    robots.push_back(std::move(r));
  }
  top.Finish();
  return robots;
}

std::vector<RobotEntry> LoadRobotsFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot read the robots file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseRobotsFile(text.str(), file);
}

std::vector<RobotScenario> LoadRobotScenarios(const std::string& file,
                                              const std::vector<std::string>& overrides) {
  std::vector<RobotScenario> out;
  for (const RobotEntry& r : LoadRobotsFile(file)) {
    std::vector<std::string> set = r.set;
    set.insert(set.end(), overrides.begin(), overrides.end());
    try {
      out.push_back({r.robot_id, LoadScenario(r.scenario, set)});
    } catch (const std::exception& e) {
      throw std::runtime_error("robot " + std::to_string(r.robot_id) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace wmr::scenario
