// A bare Fast DDS ping-pong with no wmr-hil code in it: the baseline the lockstep session is
// compared against. Same types (generated from idl/wmr.idl), same XML profiles file and
// endpoint profiles as a lockstep session, the reply written from the listener as wmr-controller
// does. Usage:
//   wmr_dds_pingpong pong PROFILES_XML DOMAIN [VARIANT]        (runs until killed)
//   wmr_dds_pingpong ping PROFILES_XML DOMAIN N [VARIANT]      (prints RTT percentiles as JSON)
// VARIANT is "lockstep" (default: RELIABLE, KEEP_LAST 8) or "default" (BEST_EFFORT).

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "wmr/metrics/percentile.hpp"

#include "wmr/msg/wmrPubSubTypes.h"

using namespace eprosima::fastdds::dds;

namespace {

struct Entities {
  DomainParticipant* participant{nullptr};
  Publisher* pub{nullptr};
  Subscriber* sub{nullptr};
  Topic* sensor{nullptr};
  Topic* command{nullptr};
};

Entities Make(const char* xml, int domain) {
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(xml) !=
      ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "cannot load %s\n", xml);
    std::exit(2);
  }
  Entities e;
  // The project's loopback-only participant profile, never the built-in defaults.
  e.participant = DomainParticipantFactory::get_instance()->create_participant_with_profile(
      domain, "wmr_participant");
  if (e.participant == nullptr) std::exit(2);
  TypeSupport st(new wmr::msg::SensorSamplePubSubType());
  TypeSupport ct(new wmr::msg::CommandPubSubType());
  st.register_type(e.participant);
  ct.register_type(e.participant);
  e.sensor = e.participant->create_topic("wmr/sensor", st.get_type_name(), TOPIC_QOS_DEFAULT);
  e.command = e.participant->create_topic("wmr/command", ct.get_type_name(), TOPIC_QOS_DEFAULT);
  e.pub = e.participant->create_publisher(PUBLISHER_QOS_DEFAULT);
  e.sub = e.participant->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  return e;
}

std::string Profile(const std::string& stem, const std::string& variant, const char* role) {
  return stem + (variant == "lockstep" ? "_lockstep_" : "_") + role;
}

class Pong : public DataReaderListener {
 public:
  DataWriter* writer{nullptr};
  void on_data_available(DataReader* reader) override {
    wmr::msg::SensorSample s;
    SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      wmr::msg::Command c;
      c.robot_id(s.robot_id());
      c.seq(s.seq());
      writer->write(&c);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s pong|ping PROFILES_XML DOMAIN [N] [VARIANT]\n", argv[0]);
    return 2;
  }
  const std::string role = argv[1];
  Entities e = Make(argv[2], std::atoi(argv[3]));
  if (role == "pong") {
    const std::string variant = argc > 4 ? argv[4] : "lockstep";
    Pong pong;
    pong.writer =
        e.pub->create_datawriter_with_profile(e.command, Profile("wmr_command", variant, "writer"));
    e.sub->create_datareader_with_profile(e.sensor, Profile("wmr_sensor", variant, "reader"),
                                          &pong);
    for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  const long n = argc > 4 ? std::atol(argv[4]) : 10000;
  const std::string variant = argc > 5 ? argv[5] : "lockstep";
  DataWriter* w =
      e.pub->create_datawriter_with_profile(e.sensor, Profile("wmr_sensor", variant, "writer"));
  DataReader* r =
      e.sub->create_datareader_with_profile(e.command, Profile("wmr_command", variant, "reader"));
  PublicationMatchedStatus pm;
  SubscriptionMatchedStatus sm;
  for (int i = 0; i < 1000; ++i) {
    w->get_publication_matched_status(pm);
    r->get_subscription_matched_status(sm);
    if (pm.current_count > 0 && sm.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::vector<double> rtt_us;
  rtt_us.reserve(n);
  long lost = 0;
  wmr::msg::SensorSample s;
  wmr::msg::Command c;
  SampleInfo info;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < n; ++k) {
    s.seq(k);
    const auto t0 = std::chrono::steady_clock::now();
    w->write(&s);
    bool got = false;
    while (!got && r->wait_for_unread_message(eprosima::fastrtps::Duration_t(1, 0))) {
      while (r->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data && c.seq() == static_cast<unsigned long long>(k)) got = true;
      }
    }
    if (!got) {
      ++lost;
      continue;
    }
    rtt_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::sort(rtt_us.begin(), rtt_us.end());
  auto q = [&](double p) { return rtt_us.empty() ? 0.0 : wmr::metrics::NearestRank(rtt_us, p); };
  double mean = 0;
  for (double v : rtt_us) mean += v;
  mean = rtt_us.empty() ? 0 : mean / rtt_us.size();
  std::printf(
      "{\"variant\": \"%s\", \"round_trips\": %zu, \"lost\": %ld, \"wall_s\": %.4f, "
      "\"rtt_us\": {\"min\": %.1f, \"p50\": %.1f, \"p90\": %.1f, \"p99\": %.1f, \"max\": %.1f, "
      "\"mean\": %.1f}}\n",
      variant.c_str(), rtt_us.size(), lost, wall_s, q(0), q(0.5), q(0.9), q(0.99), q(1.0), mean);
  // Empty histories first (services/dds/README.md, "Teardown").
  std::vector<DataWriter*> writers;
  if (e.pub->get_datawriters(writers)) {
    for (DataWriter* w : writers) {
      std::size_t removed = 0;
      w->clear_history(&removed);
    }
  }
  e.participant->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(e.participant);
  return lost == 0 ? 0 : 1;
}
