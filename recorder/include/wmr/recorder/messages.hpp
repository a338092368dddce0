#pragma once
// Translation between the wmr::msg types and what a recording holds (no participant):
// - the CDR bytes of a sample, exactly as Fast DDS puts it on the wire: the generated
//   PubSubType's serialize() into a SerializedPayload_t, 4-byte encapsulation header included
//   (CDR_LE, 0x00 0x01 0x00 0x00, on x86), then the plain-CDR body;
// - every field of every type by name, for CSV export and field-by-field comparison.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/dds/topic_traits.hpp"
#include "wmr/msg/wmr.h"

namespace wmr::recorder {

// The wmr-hil topics, in the order the recorder creates its channels.
inline constexpr std::string_view kAllTopics[] = {
    msg::kSensorTopic,          msg::kCommandTopic, msg::kGroundTruthTopic,
    msg::kControllerStateTopic, msg::kHealthTopic,  msg::kParameterRequestTopic,
    msg::kParameterAnswerTopic};

// "wmr::msg::SensorSample" and the like: the generated TopicDataType's name, used as the MCAP
// schema name and the channel's "type" metadata.
template <class T>
std::string TypeName() {
  typename dds::TopicTraits<T>::PubSubType type;
  return type.getName();
}

// The sample's serialized payload (encapsulation header + CDR). Empty if serialization failed.
template <class T>
std::vector<std::byte> SerializeCdr(const T& sample);

// Decodes a payload written by SerializeCdr (or taken off the wire). False on malformed input;
// never throws.
template <class T>
bool DeserializeCdr(std::span<const std::byte> payload, T& out) noexcept;

// Calls f(name, value) for each field in IDL order. Values are the members' own types (integers,
// double, bool, enum, fixed_string); names are the IDL member names.
template <class F>
void VisitFields(const msg::SensorSample& m, F&& f) {
  f("robot_id", m.robot_id());
  f("seq", m.seq());
  f("t_s", m.t_s());
  f("stamp_ns", m.stamp_ns());
  f("e1_m", m.e1_m());
  f("e2_m", m.e2_m());
  f("e3_rad", m.e3_rad());
  f("pot_linear_raw", m.pot_linear_raw());
  f("pot_angle_raw", m.pot_angle_raw());
  f("w_rw_rad_s", m.w_rw_rad_s());
  f("w_lw_rad_s", m.w_lw_rad_s());
  f("l_m", m.l_m());
  f("omega_r_rad_s", m.omega_r_rad_s());
  f("flags", m.flags());
}

template <class F>
void VisitFields(const msg::Command& m, F&& f) {
  f("robot_id", m.robot_id());
  f("seq", m.seq());
  f("stamp_ns", m.stamp_ns());
  f("mode", m.mode());
  f("tau_rw_nm", m.tau_rw_nm());
  f("tau_lw_nm", m.tau_lw_nm());
  f("w_rw_sp_rad_s", m.w_rw_sp_rad_s());
  f("w_lw_sp_rad_s", m.w_lw_sp_rad_s());
  f("ldot_m_s", m.ldot_m_s());
  f("flags", m.flags());
}

template <class F>
void VisitFields(const msg::GroundTruth& m, F&& f) {
  f("robot_id", m.robot_id());
  f("seq", m.seq());
  f("t_s", m.t_s());
  f("stamp_ns", m.stamp_ns());
  f("x_m", m.x_m());
  f("y_m", m.y_m());
  f("phi_rad", m.phi_rad());
  f("xw_m", m.xw_m());
  f("yw_m", m.yw_m());
  f("xr_m", m.xr_m());
  f("yr_m", m.yr_m());
  f("phir_rad", m.phir_rad());
  f("l_m", m.l_m());
  f("v_m_s", m.v_m_s());
  f("w_rad_s", m.w_rad_s());
  f("w_rw_rad_s", m.w_rw_rad_s());
  f("w_lw_rad_s", m.w_lw_rad_s());
  f("e1_m", m.e1_m());
  f("e2_m", m.e2_m());
  f("e3_rad", m.e3_rad());
  f("tau_rw_nm", m.tau_rw_nm());
  f("tau_lw_nm", m.tau_lw_nm());
  f("ldot_m_s", m.ldot_m_s());
  f("v_weld_m_s", m.v_weld_m_s());
  f("f1", m.f1());
  f("f2", m.f2());
  f("safe_state", m.safe_state());
  f("command_seq", m.command_seq());
}

template <class F>
void VisitFields(const msg::ControllerState& m, F&& f) {
  f("robot_id", m.robot_id());
  f("seq", m.seq());
  f("t_s", m.t_s());
  f("stamp_ns", m.stamp_ns());
  f("s1", m.s1());
  f("s2", m.s2());
  f("u1", m.u1());
  f("u2", m.u2());
  f("e1_dot", m.e1_dot());
  f("e3_dot", m.e3_dot());
  f("saturated", m.saturated());
}

template <class F>
void VisitFields(const msg::Health& m, F&& f) {
  f("robot_id", m.robot_id());
  f("process", m.process());
  f("stamp_ns", m.stamp_ns());
  f("state", m.state());
  f("cycles", m.cycles());
  f("deadline_misses", m.deadline_misses());
  f("late_samples", m.late_samples());
  f("overruns", m.overruns());
  f("liveliness_lost", m.liveliness_lost());
  f("jitter_p50_us", m.jitter_p50_us());
  f("jitter_max_us", m.jitter_max_us());
  f("message", m.message());
}

// The assignments as one text, "name=value;name=value" (the CSV's one column for the sequence).
inline std::string JoinAssignments(const msg::ParameterRequest& m) {
  std::string out;
  for (const auto& a : m.values()) {
    if (!out.empty()) out += ';';
    out += a.name().to_string() + "=" + a.value().to_string();
  }
  return out;
}

template <class F>
void VisitFields(const msg::ParameterRequest& m, F&& f) {
  f("robot_id", m.robot_id());
  f("process", m.process());
  f("request_id", m.request_id());
  f("stamp_ns", m.stamp_ns());
  f("has_apply_seq", m.has_apply_seq());
  f("apply_seq", m.apply_seq());
  f("values", JoinAssignments(m));
}

template <class F>
void VisitFields(const msg::ParameterAnswer& m, F&& f) {
  f("robot_id", m.robot_id());
  f("process", m.process());
  f("request_id", m.request_id());
  f("stamp_ns", m.stamp_ns());
  f("outcome", m.outcome());
  f("reason", m.reason());
  f("applied_seq", m.applied_seq());
  f("applied_t_s", m.applied_t_s());
  f("name", m.name());
  f("message", m.message());
}

// The CSV header line of T (field names, comma separated, no newline).
template <class T>
std::string CsvHeaderOf() {
  std::string line;
  VisitFields(T{}, [&line](std::string_view name, const auto&) {
    if (!line.empty()) line += ',';
    line += name;
  });
  return line;
}

// One CSV line of `m` (no newline): doubles in their shortest form that reads back exactly,
// enums as their integer value, booleans 0/1, strings quoted when they hold , " or a newline.
template <class T>
std::string CsvRowOf(const T& m);

}  // namespace wmr::recorder
