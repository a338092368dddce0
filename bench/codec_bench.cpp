// The wire codecs' speed, no I/O: the CDR encode/decode of each wmr::msg topic type exactly as
// Fast DDS does it (the generated PubSubType's serialize() into a SerializedPayload_t, 4-byte
// encapsulation header included, and deserialize() back), and the serial board link codec
// (serial_bridge/protocol: wmr::serial::EncodeTo + StreamDecoder::Push) on one SENSOR_REPORT and
// one SETPOINT frame. Run: build/bench/wmr_codec_bench

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "wmr/msg/wmr.h"
#include "wmr/msg/wmrPubSubTypes.h"
#include "wmr/serial/codec.h"
#include "wmr/serial/messages.h"
#include "wmr/serial/stream_decoder.h"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

// Plausible values (a mid-run sample of the paper scenario), not zeros: CDR cost does not depend
// on the values of fixed-size fields, but string lengths do (Health).
wmr::msg::SensorSample MakeSensor() {
  wmr::msg::SensorSample s;
  s.robot_id(1);
  s.seq(4242);
  s.t_s(42.42);
  s.stamp_ns(1'234'567'890'123);
  s.e1_m(0.0012);
  s.e2_m(-0.0031);
  s.e3_rad(0.021);
  s.pot_linear_raw(512);
  s.pot_angle_raw(498);
  s.w_rw_rad_s(3.1);
  s.w_lw_rad_s(2.9);
  s.l_m(0.12);
  s.omega_r_rad_s(0.05);
  s.flags(0);
  return s;
}

wmr::msg::Command MakeCommand() {
  wmr::msg::Command c;
  c.robot_id(1);
  c.seq(4242);
  c.stamp_ns(1'234'567'990'123);
  c.tau_rw_nm(0.011);
  c.tau_lw_nm(0.012);
  c.w_rw_sp_rad_s(3.0);
  c.w_lw_sp_rad_s(2.8);
  c.ldot_m_s(0.0005);
  return c;
}

wmr::msg::GroundTruth MakeGroundTruth() {
  wmr::msg::GroundTruth g;
  g.robot_id(1);
  g.seq(4242);
  g.t_s(42.42);
  g.stamp_ns(1'234'567'890'123);
  g.x_m(0.3);
  g.y_m(0.4);
  g.phi_rad(0.1);
  g.l_m(0.12);
  g.v_m_s(0.01);
  g.tau_rw_nm(0.011);
  g.tau_lw_nm(0.012);
  g.command_seq(4241);
  return g;
}

wmr::msg::ControllerState MakeControllerState() {
  wmr::msg::ControllerState c;
  c.robot_id(1);
  c.seq(4242);
  c.t_s(42.42);
  c.stamp_ns(1'234'567'990'123);
  c.s1(0.001);
  c.s2(-0.002);
  c.u1(0.01);
  c.u2(0.02);
  c.saturated(false);
  return c;
}

wmr::msg::Health MakeHealth() {
  wmr::msg::Health h;
  h.robot_id(1);
  h.process("plant_server");
  h.stamp_ns(1'234'567'890'123);
  h.cycles(4242);
  h.jitter_p50_us(80.0);
  h.jitter_max_us(900.0);
  h.message("");
  return h;
}

template <class PubSub, class T>
void BM_CdrEncode(benchmark::State& state, T sample) {
  PubSub type;
  SerializedPayload_t payload(type.m_typeSize);
  for (auto _ : state) {
    payload.length = 0;
    payload.pos = 0;
    benchmark::DoNotOptimize(type.serialize(&sample, &payload));
    benchmark::ClobberMemory();
  }
  state.counters["bytes"] = static_cast<double>(payload.length);
}

template <class PubSub, class T>
void BM_CdrDecode(benchmark::State& state, T sample) {
  PubSub type;
  SerializedPayload_t payload(type.m_typeSize);
  if (!type.serialize(&sample, &payload)) {
    state.SkipWithError("serialize failed");
    return;
  }
  T out;
  for (auto _ : state) {
    payload.pos = 0;
    benchmark::DoNotOptimize(type.deserialize(&payload, &out));
    benchmark::ClobberMemory();
  }
  state.counters["bytes"] = static_cast<double>(payload.length);
}

template <class PubSub, class T>
void RegisterCdr(const char* name, const T& sample) {
  benchmark::RegisterBenchmark(
      (std::string("BM_CdrEncode/") + name).c_str(),
      [sample](benchmark::State& st) { BM_CdrEncode<PubSub>(st, sample); });
  benchmark::RegisterBenchmark(
      (std::string("BM_CdrDecode/") + name).c_str(),
      [sample](benchmark::State& st) { BM_CdrDecode<PubSub>(st, sample); });
}

wmr::serial::Message SensorReportFrame() {
  return {17, wmr::serial::SensorReport{512, 498, 3.1, 2.9, 0.12, 0, 0, 4242}};
}
wmr::serial::Message SetpointFrame() {
  return {18, wmr::serial::Setpoint{3.0, 2.8, 0.0005, 17, true}};
}

// SI message -> fixed-point wire struct -> CRC -> COBS, into a reserved vector (no allocation).
void BM_SerialEncode(benchmark::State& state, wmr::serial::Message message) {
  std::vector<std::uint8_t> out;
  out.reserve(wmr::serial::kMaxEncodedFrame);
  for (auto _ : state) {
    out.clear();
    benchmark::DoNotOptimize(wmr::serial::EncodeTo(message, out));
    benchmark::ClobberMemory();
  }
  state.counters["bytes"] = static_cast<double>(out.size());
}

// One whole frame pushed into the stream decoder: COBS, CRC, range checks, wire -> SI.
void BM_SerialDecode(benchmark::State& state, wmr::serial::Message message) {
  const std::vector<std::uint8_t> frame = wmr::serial::Encode(message);
  wmr::serial::StreamDecoder decoder;
  std::vector<wmr::serial::Message> out;
  out.reserve(4);
  for (auto _ : state) {
    out.clear();
    decoder.Push(frame, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  if (decoder.counters().frames_ok != static_cast<std::uint64_t>(state.iterations())) {
    state.SkipWithError("decoder rejected frames");
  }
  state.counters["bytes"] = static_cast<double>(frame.size());
}

BENCHMARK_CAPTURE(BM_SerialEncode, SensorReport, SensorReportFrame());
BENCHMARK_CAPTURE(BM_SerialDecode, SensorReport, SensorReportFrame());
BENCHMARK_CAPTURE(BM_SerialEncode, Setpoint, SetpointFrame());
BENCHMARK_CAPTURE(BM_SerialDecode, Setpoint, SetpointFrame());

}  // namespace

int main(int argc, char** argv) {
  namespace m = wmr::msg;
  RegisterCdr<m::SensorSamplePubSubType>("SensorSample", MakeSensor());
  RegisterCdr<m::CommandPubSubType>("Command", MakeCommand());
  RegisterCdr<m::GroundTruthPubSubType>("GroundTruth", MakeGroundTruth());
  RegisterCdr<m::ControllerStatePubSubType>("ControllerState", MakeControllerState());
  RegisterCdr<m::HealthPubSubType>("Health", MakeHealth());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
