#pragma once

// Which Fast DDS profiles file is in force, and loading it.
//
// Order: an explicit path (config key or command-line option) > the file named by the
// environment variable FASTRTPS_DEFAULT_PROFILES_FILE (Fast DDS loads it by itself; we detect it
// and do not load a second default over it) > the shipped config/dds/loopback.xml.
//
// Fast DDS keeps ONE profile store per process and profile names must be unique in it, so a
// process uses one profiles file: loading a second, different file throws.

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace wmr::dds {

// Where log lines of the DDS set-up go (stderr when empty). Set-up code only, never the loop.
using LogFn = std::function<void(std::string_view line)>;

enum class ProfileSource { kExplicit, kEnvironment, kShipped };
std::string_view ToString(ProfileSource source) noexcept;

struct LoadedProfiles {
  std::filesystem::path file;  // absolute path of the profiles file in force
  ProfileSource source = ProfileSource::kShipped;
};

inline constexpr const char* kProfilesEnvVar = "FASTRTPS_DEFAULT_PROFILES_FILE";

// The path of a profiles file shipped in config/dds ("loopback.xml", "shm.xml"): looked up next to
// the install location (<dir of the executable>/../share/wmr_hil/dds/) and then in the source tree
// this library was built from (so build-tree runs work from any working directory). Throws
// std::runtime_error naming the places it looked in.
std::filesystem::path FindShippedProfilesFile(std::string_view file_name = "loopback.xml");

// Decides which profiles file is in force (order above), loads it into Fast DDS and logs which
// file it is. Idempotent for the same file. Throws std::runtime_error if the file does not exist,
// does not parse, or another file was loaded before in this process.
LoadedProfiles LoadProfiles(const std::filesystem::path& explicit_path = {}, const LogFn& log = {});

}  // namespace wmr::dds
