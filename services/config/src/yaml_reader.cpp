#include "wmr/config/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace wmr::config {
namespace {

std::string Show(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(nothing)";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// YAML is Unicode text of printable characters (YAML 1.2, 5.1: tab, LF, CR, U+0020..U+007E,
// U+0085, U+00A0..U+D7FF, U+E000..U+FFFD, U+10000..U+10FFFF), here UTF-8. yaml-cpp takes other
// bytes as they are, and a key or name holding them does not survive being written back (the
// launcher's DIR/session.yaml) or being part of a file name (a NUL). Returns what is wrong with
// the first bad character, empty if there is none; `at` is its offset.
std::string CheckText(std::string_view text, std::size_t& at) {
  const auto said = [](const char* format, unsigned value) {
    char buf[96];
    std::snprintf(buf, sizeof buf, format, value);
    return std::string(buf);
  };
  constexpr const char* kNotUtf8 = "byte 0x%02X is not UTF-8 (YAML files are UTF-8 text)";
  constexpr const char* kControl = "control character U+%04X (not allowed in YAML)";
  for (std::size_t i = 0; i < text.size();) {
    at = i;
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < 0x80) {
      if ((b < 0x20 && b != '\t' && b != '\n' && b != '\r') || b == 0x7F) return said(kControl, b);
      ++i;
      continue;
    }
    const std::size_t n = b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : b >= 0xC0 ? 2 : 0;
    if (n == 0 || b > 0xF4 || i + n > text.size()) return said(kNotUtf8, b);
    char32_t c = b & (0x7F >> n);
    for (std::size_t k = 1; k < n; ++k) {
      const auto cont = static_cast<unsigned char>(text[i + k]);
      if ((cont & 0xC0) != 0x80) return said(kNotUtf8, b);
      c = (c << 6) | (cont & 0x3F);
    }
    constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};  // shorter forms are invalid
    if (c < kSmallest[n] || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return said(kNotUtf8, b);
    if ((c < 0xA0 && c != 0x85) || c == 0xFFFE || c == 0xFFFF) {
      return said(kControl, static_cast<unsigned>(c));
    }
    i += n;
  }
  return {};
}

}  // namespace

YAML::Node ParseYaml(std::string_view text, const std::string& name) {
  std::size_t at = 0;
  if (const std::string problem = CheckText(text, at); !problem.empty()) {
    const std::string_view before = text.substr(0, at);
    const std::size_t line =
        1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
    const std::size_t line_start = before.rfind('\n');
    const std::size_t column = at - (line_start == before.npos ? 0 : line_start + 1) + 1;
    throw ConfigError(name + ": line " + std::to_string(line) + ", column " +
                      std::to_string(column) + ": " + problem);
  }
  try {
    YAML::Node root = YAML::Load(std::string(text));
    if (!root.IsMap()) throw ConfigError(name + ": the top level must be a map of keys");
    return root;
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ": not valid YAML: " + e.what());
  }
}

YAML::Node LoadYamlFile(const std::string& path) {
  // A configuration file names others (base:, robot:): a device or a FIFO there (/dev/zero,
  // /dev/stdin) would be read forever, so only a regular file is read, and at most the limit.
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw ConfigError(path + ": cannot open the file" + (ec ? ": " + ec.message() : ""));
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError(path + ": not a regular file (a configuration file is a YAML file)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the file");
  // In pieces up to one byte past the limit: a buffer of the limit's size, zeroed for every file
  // read, was most of wmr-sim's start-up (3 files, 1 MiB each).
  std::string text;
  char piece[1 << 14];
  while (text.size() <= kMaxConfigFileBytes &&
         in.read(piece, static_cast<std::streamsize>(
                            std::min(sizeof piece, kMaxConfigFileBytes + 1 - text.size())))
                 .gcount() > 0) {
    text.append(piece, static_cast<std::size_t>(in.gcount()));
  }
  if (text.size() > kMaxConfigFileBytes) {
    throw ConfigError(path + ": larger than " + std::to_string(kMaxConfigFileBytes >> 20) +
                      " MiB: not a configuration file");
  }
  return ParseYaml(text, path);
}

void ApplyOverride(YAML::Node& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("override '" + assignment + "': expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::ParserException& e) {
    throw ConfigError("override '" + assignment + "': value is not valid YAML: " + e.what());
  }
  std::vector<std::string> keys;
  std::stringstream ss(path);
  for (std::string k; std::getline(ss, k, '.');) {
    if (k.empty()) throw ConfigError("override '" + assignment + "': empty key in the path");
    keys.push_back(k);
  }
  // yaml-cpp nodes are handles: walk with reset() so that assignment does not overwrite parents.
  YAML::Node cur = root;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    if (cur[keys[i]] && !cur[keys[i]].IsMap()) {
      throw ConfigError("override '" + assignment + "': " + keys[i] + " is not a map");
    }
    if (!cur[keys[i]]) cur[keys[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = cur[keys[i]];
    cur.reset(next);
  }
  cur[keys.back()] = value;
}

YAML::Node DeepMerge(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    if (!kv.first.IsScalar()) {
      throw ConfigError("a key must be a name, got " + Show(kv.first));
    }
    const std::string key = kv.first.Scalar();
    out[key] = base[key] ? DeepMerge(base[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

namespace {

YAML::Node LoadWithBase(const std::filesystem::path& path,
                        const std::vector<std::string>& file_keys, std::vector<std::string>& chain);

// The name a cycle of base: files is detected by. A name the system refuses (too long, a loop of
// links) is a ConfigError, not std::filesystem's own error.
std::string CanonicalName(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  if (ec) throw ConfigError(path.string() + ": cannot use this file name: " + ec.message());
  return canonical.string();
}

// `node` was read from `path`: makes its file keys relative to that file's folder and merges it
// over its `base:` file, if it names one.
YAML::Node ResolveBase(YAML::Node node, const std::filesystem::path& path,
                       const std::vector<std::string>& file_keys, std::vector<std::string>& chain) {
  for (const std::string& key : file_keys) {
    // "list[].key": `key` of every map in the list `list` (a session's robots[].scenario).
    if (const std::size_t each = key.find("[]."); each != std::string::npos) {
      YAML::Node list = node[key.substr(0, each)];
      const std::string sub = key.substr(each + 3);
      for (std::size_t i = 0; list && list.IsSequence() && i < list.size(); ++i) {
        YAML::Node item = list[i];
        if (item.IsMap() && item[sub] && item[sub].IsScalar() &&
            std::filesystem::path(item[sub].Scalar()).is_relative()) {
          item[sub] = (path.parent_path() / item[sub].Scalar()).lexically_normal().string();
        }
      }
      continue;
    }
    if (node[key] && node[key].IsScalar() &&
        std::filesystem::path(node[key].Scalar()).is_relative()) {
      node[key] = (path.parent_path() / node[key].Scalar()).lexically_normal().string();
    }
  }
  if (!node["base"]) return node;
  if (!node["base"].IsScalar()) throw ConfigError(path.string() + ": base: must be a file name");
  const std::filesystem::path base_path = path.parent_path() / node["base"].Scalar();
  node.remove("base");
  YAML::Node base;
  try {
    base = LoadWithBase(base_path, file_keys, chain);
  } catch (const ConfigError& e) {
    throw ConfigError(path.string() + ": base: " + e.what());  // which file named it
  }
  try {
    return DeepMerge(base, node);
  } catch (const ConfigError& e) {
    throw ConfigError(path.string() + ": " + e.what());
  }
}

YAML::Node LoadWithBase(const std::filesystem::path& path,
                        const std::vector<std::string>& file_keys,
                        std::vector<std::string>& chain) {
  const std::string canonical = CanonicalName(path);
  for (const auto& seen : chain) {
    if (seen == canonical) throw ConfigError(path.string() + ": base files form a cycle");
  }
  chain.push_back(canonical);
  return ResolveBase(LoadYamlFile(path.string()), path, file_keys, chain);
}

}  // namespace

YAML::Node LoadYamlWithBase(const std::string& path, const std::vector<std::string>& file_keys) {
  std::vector<std::string> chain;
  return LoadWithBase(path, file_keys, chain);
}

YAML::Node ParseYamlWithBase(std::string_view text, const std::string& path,
                             const std::vector<std::string>& file_keys) {
  std::vector<std::string> chain{CanonicalName(path)};
  return ResolveBase(ParseYaml(text, path), path, file_keys, chain);
}

MapReader::MapReader(YAML::Node node, std::string file, std::string prefix)
    : node_(std::move(node)),
      file_(std::move(file)),
      prefix_(std::move(prefix)),
      used_(std::make_shared<std::set<std::string>>()) {
  if (!node_.IsMap()) {
    throw ConfigError(file_ + ": " + (prefix_.empty() ? "top level" : prefix_) +
                      " must be a map, got " + Show(node_));
  }
}

std::string MapReader::Where(const std::string& key) const { return file_ + ": " + prefix_ + key; }

void MapReader::Fail(const std::string& key, const std::string& what, ConfigProblem problem) const {
  throw ConfigError(Where(key) + ": " + what, problem);
}

bool MapReader::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

bool MapReader::HasMap(const std::string& key) const { return Has(key) && node_[key].IsMap(); }

YAML::Node MapReader::Get(const std::string& key) {
  used_->insert(key);
  YAML::Node n = node_[key];
  if (!n) Fail(key, "missing (required)");
  return n;
}

double MapReader::Number(const std::string& key) {
  const YAML::Node n = Get(key);
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
    Fail(key, "= " + Show(n) + ": not a number", ConfigProblem::kWrongType);
  }
  if (!std::isfinite(v)) {
    Fail(key, "= " + Show(n) + ": must be a finite number", ConfigProblem::kNotFinite);
  }
  return v;
}

double MapReader::Number(const std::string& key, double fallback) {
  if (!Has(key)) {
    used_->insert(key);
    return fallback;
  }
  return Number(key);
}

double MapReader::Positive(const std::string& key) {
  const double v = Number(key);
  if (!(v > 0.0)) Fail(key, "= " + Show(node_[key]) + ": must be > 0", ConfigProblem::kOutOfRange);
  return v;
}

double MapReader::Positive(const std::string& key, double fallback) {
  if (!Has(key)) {
    used_->insert(key);
    return fallback;
  }
  return Positive(key);
}

double MapReader::NonNegative(const std::string& key) {
  const double v = Number(key);
  if (v < 0.0) Fail(key, "= " + Show(node_[key]) + ": must be >= 0", ConfigProblem::kOutOfRange);
  return v;
}

double MapReader::NonNegative(const std::string& key, double fallback) {
  if (!Has(key)) {
    used_->insert(key);
    return fallback;
  }
  return NonNegative(key);
}

std::uint64_t MapReader::Unsigned(const std::string& key, std::uint64_t fallback) {
  if (!Has(key)) {
    used_->insert(key);
    return fallback;
  }
  const YAML::Node n = Get(key);
  std::uint64_t v = 0;
  const std::string text = n.IsScalar() ? n.Scalar() : "";
  if (text.empty() || text[0] == '-' || !YAML::convert<std::uint64_t>::decode(n, v)) {
    Fail(key, "= " + Show(n) + ": must be a whole number >= 0");
  }
  return v;
}

bool MapReader::Bool(const std::string& key, bool fallback) {
  if (!Has(key)) {
    used_->insert(key);
    return fallback;
  }
  const YAML::Node n = Get(key);
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    Fail(key, "= " + Show(n) + ": must be true or false", ConfigProblem::kWrongType);
  }
  return v;
}

std::string MapReader::String(const std::string& key) {
  const YAML::Node n = Get(key);
  if (!n.IsScalar()) Fail(key, "= " + Show(n) + ": must be a string", ConfigProblem::kWrongType);
  return n.Scalar();
}

std::string MapReader::String(const std::string& key, const std::string& fallback) {
  if (!Has(key)) {
    used_->insert(key);
    return fallback;
  }
  return String(key);
}

std::string MapReader::Choice(const std::string& key, const std::vector<std::string>& choices,
                              const std::string& fallback) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  if (!Has(key) && fallback.empty()) Fail(key, "missing (required): one of " + list);
  const std::string v = String(key, fallback);
  for (const auto& c : choices) {
    if (v == c) return v;
  }
  Fail(key, "= '" + v + "': must be one of " + list, ConfigProblem::kOutOfRange);
}

std::vector<double> MapReader::Numbers(const std::string& key, std::size_t n) {
  const YAML::Node node = Get(key);
  if (!node.IsSequence() || node.size() != n) {
    Fail(key, "= " + Show(node) + ": must be a list of " + std::to_string(n) + " numbers");
  }
  std::vector<double> out;
  for (const auto& item : node) {
    double v = 0.0;
    if (!item.IsScalar() || !YAML::convert<double>::decode(item, v) || !std::isfinite(v)) {
      Fail(key, "= " + Show(node) + ": must be a list of " + std::to_string(n) + " finite numbers");
    }
    out.push_back(v);
  }
  return out;
}

MapReader MapReader::Map(const std::string& key) {
  const YAML::Node n = Get(key);
  if (!n.IsMap()) Fail(key, "= " + Show(n) + ": must be a map of keys", ConfigProblem::kWrongType);
  return MapReader(n, file_, prefix_ + key + ".");
}

std::vector<MapReader> MapReader::MapList(const std::string& key) {
  const YAML::Node n = Get(key);
  if (!n.IsSequence()) Fail(key, "= " + Show(n) + ": must be a list");
  std::vector<MapReader> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string name = key + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) Fail(name, "= " + Show(n[i]) + ": must be a map of keys");
    out.emplace_back(n[i], file_, prefix_ + name + ".");
  }
  return out;
}

void MapReader::Finish() const {
  std::string unknown;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      throw ConfigError(file_ + ": " + (prefix_.empty() ? "top level" : prefix_) +
                        ": a key must be a name, got " + Show(kv.first));
    }
    const std::string k = kv.first.Scalar();
    if (!used_->count(k)) unknown += (unknown.empty() ? "" : ", ") + prefix_ + k;
  }
  if (!unknown.empty()) {
    throw ConfigError(file_ + ": unknown key(s): " + unknown, ConfigProblem::kUnknownKey);
  }
}

}  // namespace wmr::config
