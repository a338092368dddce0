#include "wmr/dds/profiles.hpp"

#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace wmr::dds {
namespace {

namespace fs = std::filesystem;
using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastrtps::types::ReturnCode_t;

void Log(const LogFn& log, std::string_view line) {
  if (log) {
    log(line);
  } else {
    std::cerr << "[wmr::dds] " << line << '\n';
  }
}

fs::path ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path{} : exe.parent_path();
}

fs::path Canonical(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? fs::absolute(p) : c;
}

// Process-wide: Fast DDS's profile store is.
std::mutex g_mutex;
std::optional<LoadedProfiles> g_loaded;

}  // namespace

std::string_view ToString(ProfileSource source) noexcept {
  switch (source) {
    case ProfileSource::kExplicit:
      return "explicit";
    case ProfileSource::kEnvironment:
      return "environment";
    case ProfileSource::kShipped:
      return "shipped";
  }
  return "?";
}

fs::path FindShippedProfilesFile(std::string_view file_name) {
  std::vector<fs::path> candidates;
  if (const fs::path exe_dir = ExecutableDir(); !exe_dir.empty()) {
    candidates.push_back(exe_dir / ".." / "share" / "wmr_hil" / "dds" / file_name);
  }
#ifdef WMR_DDS_SOURCE_CONFIG_DIR
  candidates.push_back(fs::path{WMR_DDS_SOURCE_CONFIG_DIR} / file_name);
#endif
  std::string tried;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return Canonical(c);
    tried += "\n  " + c.string();
  }
  throw std::runtime_error("wmr::dds: shipped DDS profiles file '" + std::string{file_name} +
                           "' not found; looked in:" + tried);
}

LoadedProfiles LoadProfiles(const fs::path& explicit_path, const LogFn& log) {
  const char* env = std::getenv(kProfilesEnvVar);
  const bool env_set = env != nullptr && *env != '\0';

  LoadedProfiles wanted;
  if (!explicit_path.empty()) {
    wanted = {Canonical(explicit_path), ProfileSource::kExplicit};
  } else if (env_set) {
    wanted = {Canonical(env), ProfileSource::kEnvironment};
  } else {
    wanted = {FindShippedProfilesFile("loopback.xml"), ProfileSource::kShipped};
  }
  std::error_code ec;
  if (!fs::is_regular_file(wanted.file, ec)) {
    throw std::runtime_error("wmr::dds: DDS profiles file '" + wanted.file.string() + "' (" +
                             std::string{ToString(wanted.source)} + ") does not exist");
  }

  std::lock_guard lock(g_mutex);
  if (g_loaded) {
    if (g_loaded->file == wanted.file) return *g_loaded;
    throw std::runtime_error("wmr::dds: DDS profiles were already loaded from '" +
                             g_loaded->file.string() + "'; cannot also load '" +
                             wanted.file.string() +
                             "' (Fast DDS keeps one profile store per process)");
  }

  auto* factory = DomainParticipantFactory::get_instance();
  if (wanted.source != ProfileSource::kEnvironment) {
    if (env_set) {
      Log(log, std::string{"warning: "} + kProfilesEnvVar + "=" + env +
                   " is set: Fast DDS loads it too, but the explicit file takes precedence for "
                   "profiles of the same name");
    } else if (fs::exists("DEFAULT_FASTRTPS_PROFILES.xml", ec)) {
      Log(log,
          "warning: ./DEFAULT_FASTRTPS_PROFILES.xml exists: Fast DDS loads it too; profiles of "
          "the same name come from '" +
              wanted.file.string() + "'");
    }
    // Loaded before Fast DDS's own default files (load_profiles below), so our profiles win
    // name clashes and our default participant profile becomes PARTICIPANT_QOS_DEFAULT.
    if (factory->load_XML_profiles_file(wanted.file.string()) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("wmr::dds: Fast DDS could not load the DDS profiles file '" +
                               wanted.file.string() + "' (see Fast DDS's log above)");
    }
  }
  // Loads FASTRTPS_DEFAULT_PROFILES_FILE (or ./DEFAULT_FASTRTPS_PROFILES.xml) once per process and
  // makes the default participant profile the factory's default QoS. Fast DDS reports a parse
  // error of this file only in its log, so the participant factory checks the profiles it needs.
  factory->load_profiles();

  g_loaded = wanted;
  Log(log, "DDS profiles in force: " + wanted.file.string() + " (" +
               std::string{ToString(wanted.source)} + ")");
  return wanted;
}

}  // namespace wmr::dds
