#pragma once
// Strict reading of YAML configuration: every key is looked up by name, every value checked,
// and keys nobody asked for are errors. Errors name the file, the dotted key and the value.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wmr::config {

/// What kind of problem a ConfigError is, for a program that answers it (a live parameter
/// request, issue 15) rather than print it. kOther: anything not below (a bad file, a cycle...).
enum class ConfigProblem : std::uint8_t {
  kOther,
  kUnknownKey,  ///< a key nobody reads
  kWrongType,   ///< not a number, not true/false, a map where a value belongs...
  kNotFinite,   ///< a number that is NaN or infinite
  kOutOfRange,  ///< a number outside its range, a name outside its choices
};

/// A configuration problem a user can fix: "<file>: <key> = <value>: <what is wrong>".
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what, ConfigProblem problem = ConfigProblem::kOther)
      : std::runtime_error(what), problem_(problem) {}
  ConfigProblem problem() const noexcept { return problem_; }

 private:
  ConfigProblem problem_;
};

/// Loads a YAML file; throws ConfigError if it cannot be read or parsed, is not a regular file
/// (a device or a FIFO is never read) or is larger than kMaxConfigFileBytes.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{1} << 20;
YAML::Node LoadYamlFile(const std::string& path);

/// Parses YAML text held in memory; `name` stands for the file in messages. The text must be UTF-8
/// of YAML's printable characters (a NUL, another control character or a byte that is not UTF-8
/// is an error naming its line and column) and the top level a map. Throws ConfigError.
YAML::Node ParseYaml(std::string_view text, const std::string& name);

/// Applies "a.b.c=value" to a YAML tree (the value parsed as YAML, so numbers stay numbers and
/// "[1, 2]" is a list). Creates maps on the way. Throws ConfigError on a malformed override.
void ApplyOverride(YAML::Node& root, const std::string& assignment);

/// Merges `over` into `base`: maps merge key by key (recursively), anything else in `over`
/// replaces what `base` holds. Returns a new tree; neither input changes. A key of `over` that is
/// not a name (a list or a map as a key) is a ConfigError.
YAML::Node DeepMerge(const YAML::Node& base, const YAML::Node& over);

/// Loads a YAML file; when its top level has `base: FILE`, that file (relative to this one) is
/// loaded the same way and this file's keys are merged over it. Cycles are an error.
/// Top-level keys named in `file_keys` hold file names; a relative one is made relative to the
/// file that names it, so a base file can point at files beside itself. A file key
/// "list[].key" names the `key` of every map in the top-level list `list`.
YAML::Node LoadYamlWithBase(const std::string& path,
                            const std::vector<std::string>& file_keys = {});
/// The same for text held in memory, read as if it were the file `path` (which need not exist):
/// `base:` and the file keys resolve against that file's folder.
YAML::Node ParseYamlWithBase(std::string_view text, const std::string& path,
                             const std::vector<std::string>& file_keys = {});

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
  /// One of `choices`; the error lists them. An empty fallback makes the key required.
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
  [[noreturn]] void Fail(const std::string& key, const std::string& what,
                         ConfigProblem problem = ConfigProblem::kOther) const;
  const std::string& file() const { return file_; }

 private:
  YAML::Node Get(const std::string& key);
  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::shared_ptr<std::set<std::string>> used_;
};

/// Runs `fn`, turning a std::invalid_argument from a model constructor into a ConfigError that
/// names the file and the section.
template <typename Fn>
auto Checked(const MapReader& map, const std::string& section, Fn&& fn) {
  try {
    return fn();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(map.file() + ": " + section + ": " + e.what());
  }
}

}  // namespace wmr::config
