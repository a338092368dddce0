// The recorder's real-time reader profiles (wmr_<topic>_recorder_reader) against the topics' own
// reader profiles, as Fast DDS parses them from one profiles file (argv[1]; one file per
// process, since Fast DDS keeps one profile store): every QoS policy that takes part in matching
// or delivery (ReaderQos, compared whole) must be the topic reader's, and the history must be
// KEEP_LAST, at least as deep as the topic reader's and at least kMinDepth, and not capped by
// the resource limits (Fast DDS's default max_samples_per_instance is 400). Exit 0: every
// profile passes; 1: each failure printed; 2: the file did not load.

#include <cstdio>
#include <string>

#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

namespace {

using eprosima::fastrtps::SubscriberAttributes;
using eprosima::fastrtps::xmlparser::XMLP_ret;
using eprosima::fastrtps::xmlparser::XMLProfileManager;

struct Expect {
  const char* stem;
  int min_depth;
};
// wmr/health keeps one state per process at most 1 Hz plus changes: 64 is plenty.
constexpr Expect kProfiles[] = {{"wmr_sensor", 1024},
                                {"wmr_command", 1024},
                                {"wmr_ground_truth", 1024},
                                {"wmr_controller_state", 1024},
                                {"wmr_health", 64}};

int Check(const Expect& e, const std::string& file) {
  const std::string topic_profile = std::string(e.stem) + "_reader";
  const std::string recorder_profile = std::string(e.stem) + "_recorder_reader";
  SubscriberAttributes topic, recorder;
  if (XMLProfileManager::fillSubscriberAttributes(topic_profile, topic, false) !=
      XMLP_ret::XML_OK) {
    std::printf("%s: no profile %s\n", file.c_str(), topic_profile.c_str());
    return 1;
  }
  if (XMLProfileManager::fillSubscriberAttributes(recorder_profile, recorder, false) !=
      XMLP_ret::XML_OK) {
    std::printf("%s: no profile %s\n", file.c_str(), recorder_profile.c_str());
    return 1;
  }
  int failures = 0;
  auto fail = [&](const char* what) {
    std::printf("%s: %s: %s\n", file.c_str(), recorder_profile.c_str(), what);
    ++failures;
  };
  if (!(recorder.qos == topic.qos)) fail("its QoS differs from the topic reader's");
  const auto& h = recorder.topic.historyQos;
  const auto& r = recorder.topic.resourceLimitsQos;
  if (h.kind != eprosima::fastrtps::KEEP_LAST_HISTORY_QOS) fail("history is not KEEP_LAST");
  if (h.depth < e.min_depth) fail("history shallower than the minimum");
  if (topic.topic.historyQos.kind == eprosima::fastrtps::KEEP_LAST_HISTORY_QOS &&
      h.depth < topic.topic.historyQos.depth) {
    fail("history shallower than the topic reader's");
  }
  if (r.max_samples_per_instance < h.depth) fail("max_samples_per_instance caps the depth");
  if (r.max_samples > 0 && r.max_samples < h.depth) fail("max_samples caps the depth");
  if (r.max_instances < 1) fail("max_instances < 1");
  std::printf("%s: %s: KEEP_LAST %d, max_samples_per_instance %d, max_samples %d: %s\n",
              file.c_str(), recorder_profile.c_str(), h.depth, r.max_samples_per_instance,
              r.max_samples, failures == 0 ? "ok" : "FAILED");
  return failures;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s PROFILES.xml\n", argv[0]);
    return 2;
  }
  const std::string file = argv[1];
  if (XMLProfileManager::loadXMLFile(file) != XMLP_ret::XML_OK) {
    std::printf("%s: does not load\n", file.c_str());
    return 2;
  }
  int failures = 0;
  for (const Expect& e : kProfiles) failures += Check(e, file);
  return failures == 0 ? 0 : 1;
}
