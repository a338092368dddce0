#include "wmr/recorder/messages.hpp"

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <charconv>
#include <cstring>
#include <type_traits>

namespace wmr::recorder {
namespace {

void AppendCsvString(std::string& line, std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) {
    line += s;
    return;
  }
  line += '"';
  for (const char c : s) {
    if (c == '"') line += '"';
    line += c;
  }
  line += '"';
}

template <class V>
void AppendValue(std::string& line, const V& v) {
  if constexpr (std::is_same_v<V, bool>) {
    line += v ? '1' : '0';
  } else if constexpr (std::is_enum_v<V>) {
    line += std::to_string(static_cast<std::underlying_type_t<V>>(v));
  } else if constexpr (std::is_floating_point_v<V>) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    line.append(buf, r.ptr);
  } else if constexpr (std::is_integral_v<V>) {
    line += std::to_string(v);
  } else {
    AppendCsvString(line, std::string_view(v.c_str()));
  }
}

}  // namespace

template <class T>
std::vector<std::byte> SerializeCdr(const T& sample) {
  typename dds::TopicTraits<T>::PubSubType type;
  // serialize() takes void* but only reads the sample.
  void* data = const_cast<T*>(&sample);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) return {};
  const auto* first = reinterpret_cast<const std::byte*>(payload.data);
  return {first, first + payload.length};
}

template <class T>
bool DeserializeCdr(std::span<const std::byte> bytes, T& out) noexcept {
  try {
    typename dds::TopicTraits<T>::PubSubType type;
    if (bytes.size() < 4 || bytes.size() > type.m_typeSize + 4096) return false;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
    std::memcpy(payload.data, bytes.data(), bytes.size());
    payload.length = static_cast<std::uint32_t>(bytes.size());
    return type.deserialize(&payload, &out);
  } catch (...) {  // Fast CDR throws on bad string lengths and the like
    return false;
  }
}

template <class T>
std::string CsvRowOf(const T& m) {
  std::string line;
  bool first = true;
  VisitFields(m, [&](std::string_view, const auto& v) {
    if (!first) line += ',';
    first = false;
    AppendValue(line, v);
  });
  return line;
}

#define WMR_RECORDER_INSTANTIATE(T)                                         \
  template std::vector<std::byte> SerializeCdr<T>(const T&);                \
  template bool DeserializeCdr<T>(std::span<const std::byte>, T&) noexcept; \
  template std::string CsvRowOf<T>(const T&);
WMR_RECORDER_INSTANTIATE(msg::SensorSample)
WMR_RECORDER_INSTANTIATE(msg::Command)
WMR_RECORDER_INSTANTIATE(msg::GroundTruth)
WMR_RECORDER_INSTANTIATE(msg::ControllerState)
WMR_RECORDER_INSTANTIATE(msg::Health)
WMR_RECORDER_INSTANTIATE(msg::ParameterRequest)
WMR_RECORDER_INSTANTIATE(msg::ParameterAnswer)
#undef WMR_RECORDER_INSTANTIATE

}  // namespace wmr::recorder
