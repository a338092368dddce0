#include "wmr/dds/health_reporter.hpp"

#include <utility>

#include "wmr/dds/stamp.hpp"

namespace wmr::dds {

HealthReporter::HealthReporter(Node& node, std::string process, std::uint16_t robot_id,
                               Clock::duration period, QosVariant variant,
                               EndpointCallback on_event)
    : writer_(node.CreateWriter<msg::Health>(variant, std::move(on_event))),
      process_(std::move(process)),
      robot_id_(robot_id),
      schedule_(period) {}

HealthReporter::HealthReporter(Writer<msg::Health> writer, std::string process,
                               std::uint16_t robot_id, Clock::duration period)
    : writer_(writer), process_(std::move(process)), robot_id_(robot_id), schedule_(period) {}

bool HealthReporter::Publish(msg::ProcessState state, const codec::HealthFigures& figures,
                             std::string_view message) {
  schedule_.Reported(Clock::now());
  return writer_.Write(
      codec::ToHealthMsg(process_, robot_id_, MonotonicNowNs(), state, figures, message));
}

}  // namespace wmr::dds
