#pragma once
// Strict reading of YAML configuration: every key is looked up by name, every value checked,
// and keys nobody asked for are errors. Errors name the file, the dotted key and the value.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace wmr::config {

/// A configuration problem a user can fix: "<file>: <key> = <value>: <what is wrong>".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads a YAML file; throws ConfigError if it cannot be read or parsed.
YAML::Node LoadYamlFile(const std::string& path);

/// Applies "a.b.c=value" to a YAML tree (the value parsed as YAML, so numbers stay numbers and
/// "[1, 2]" is a list). Creates maps on the way. Throws ConfigError on a malformed override.
void ApplyOverride(YAML::Node& root, const std::string& assignment);

/// A view of one YAML map that records which keys were read. Call Finish() when done: any key
/// not read is reported as unknown. Children share the record of their root.
class MapReader {
 public:
  MapReader(YAML::Node node, std::string file, std::string prefix = "");

  bool Has(const std::string& key) const;
  double Number(const std::string& key);                     // required, finite
  double Number(const std::string& key, double fallback);    // optional
  double Positive(const std::string& key);                   // required, > 0
  double Positive(const std::string& key, double fallback);  // optional, > 0
  double NonNegative(const std::string& key);
  double NonNegative(const std::string& key, double fallback);
  std::uint64_t Unsigned(const std::string& key, std::uint64_t fallback);
  bool Bool(const std::string& key, bool fallback);
  std::string String(const std::string& key);
  std::string String(const std::string& key, const std::string& fallback);
  /// One of `choices`; the error lists them.
  std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                     const std::string& fallback);
  /// A list of exactly n numbers.
  std::vector<double> Numbers(const std::string& key, std::size_t n);
  MapReader Map(const std::string& key);
  bool HasMap(const std::string& key) const;
  /// The elements of a list of maps.
  std::vector<MapReader> MapList(const std::string& key);

  /// Throws ConfigError listing every key of this map that was not read.
  void Finish() const;

  /// "<file>: <prefix><key>" for messages.
  std::string Where(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }

 private:
  YAML::Node Get(const std::string& key);
  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace wmr::config
