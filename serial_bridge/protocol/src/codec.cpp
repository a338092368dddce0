#include "wmr/serial/codec.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace wmr::serial {
namespace {

enum class OutOfRange { kRefuse, kSaturate };

EncodeStatus Worse(EncodeStatus a, EncodeStatus b) { return std::max(a, b); }

// value / lsb rounded to nearest (ties away from zero) into Int. Never produces a value from a
// NaN; out-of-range values are refused or clipped per policy.
template <typename Int>
EncodeStatus Quantise(double value, double lsb, OutOfRange policy, Int& out) {
  if (!std::isfinite(value)) {
    return EncodeStatus::kNotFinite;
  }
  const double q = std::round(value / lsb);
  constexpr double kLo = static_cast<double>(std::numeric_limits<Int>::min());
  constexpr double kHi = static_cast<double>(std::numeric_limits<Int>::max());
  if (q < kLo || q > kHi) {
    if (policy == OutOfRange::kRefuse) {
      return EncodeStatus::kOutOfRange;
    }
    out = q < kLo ? std::numeric_limits<Int>::min() : std::numeric_limits<Int>::max();
    return EncodeStatus::kSaturated;
  }
  out = static_cast<Int>(q);
  return EncodeStatus::kOk;
}

// Raw A/D counts are produced by the (simulated) converter itself: above 1023 is a bug upstream.
EncodeStatus CheckAdc(std::uint16_t counts) {
  return counts <= WMR_ADC_MAX ? EncodeStatus::kOk : EncodeStatus::kOutOfRange;
}

constexpr OutOfRange kSetpoint = OutOfRange::kRefuse;
constexpr OutOfRange kMeasured = OutOfRange::kSaturate;

EncodeStatus Fill(const Hello& in, wmr_msg& out) {
  out.id = WMR_MSG_HELLO;
  if (in.role != Role::kRobot && in.role != Role::kController) {
    return EncodeStatus::kInvalidField;
  }
  out.u.hello = {static_cast<std::uint8_t>(in.role), in.period_ms, in.nonce};
  return EncodeStatus::kOk;
}

EncodeStatus Fill(const HelloAck& in, wmr_msg& out) {
  out.id = WMR_MSG_HELLO_ACK;
  out.u.hello_ack = {
      in.board_id, in.fw_version, in.capabilities, in.nonce, static_cast<std::uint8_t>(in.role),
      in.result};
  return EncodeStatus::kOk;
}

EncodeStatus Fill(const SensorReport& in, wmr_msg& out) {
  out.id = WMR_MSG_SENSOR_REPORT;
  wmr_sensor_report& w = out.u.sensor_report;
  w.adc_linear = in.adc_linear;
  w.adc_rotary = in.adc_rotary;
  w.status = in.status;
  w.faults = in.faults;
  w.cycle = in.cycle;
  EncodeStatus s = Worse(CheckAdc(in.adc_linear), CheckAdc(in.adc_rotary));
  s = Worse(
      s, Quantise(in.wheel_speed_right_rad_s, kWheelSpeedLsbRadS, kMeasured, w.wheel_right_mrad_s));
  s = Worse(
      s, Quantise(in.wheel_speed_left_rad_s, kWheelSpeedLsbRadS, kMeasured, w.wheel_left_mrad_s));
  s = Worse(s, Quantise(in.torch_length_m, kTorchLengthLsbM, kMeasured, w.torch_length_10um));
  return s;
}

EncodeStatus Fill(const Setpoint& in, wmr_msg& out) {
  out.id = WMR_MSG_SETPOINT;
  wmr_setpoint& w = out.u.setpoint;
  w.answers = in.answers;
  w.flags = in.enable ? WMR_SETPOINT_ENABLE : 0u;
  EncodeStatus s =
      Quantise(in.wheel_speed_right_rad_s, kWheelSpeedLsbRadS, kSetpoint, w.wheel_right_mrad_s);
  s = Worse(
      s, Quantise(in.wheel_speed_left_rad_s, kWheelSpeedLsbRadS, kSetpoint, w.wheel_left_mrad_s));
  s = Worse(s, Quantise(in.torch_rate_m_s, kTorchRateLsbMS, kSetpoint, w.torch_rate_2um_s));
  return s;
}

EncodeStatus Fill(const SimSensor& in, wmr_msg& out) {
  out.id = WMR_MSG_SIM_SENSOR;
  wmr_sim_sensor& w = out.u.sim_sensor;
  w.adc_linear = in.adc_linear;
  w.adc_rotary = in.adc_rotary;
  EncodeStatus s = Worse(CheckAdc(in.adc_linear), CheckAdc(in.adc_rotary));
  s = Worse(
      s, Quantise(in.wheel_speed_right_rad_s, kWheelSpeedLsbRadS, kMeasured, w.wheel_right_mrad_s));
  s = Worse(
      s, Quantise(in.wheel_speed_left_rad_s, kWheelSpeedLsbRadS, kMeasured, w.wheel_left_mrad_s));
  s = Worse(s, Quantise(in.torch_length_m, kTorchLengthLsbM, kMeasured, w.torch_length_10um));
  s = Worse(s, Quantise(in.omega_ref_rad_s, kOmegaRefLsbRadS, kMeasured, w.omega_ref_100urad_s));
  return s;
}

EncodeStatus Fill(const BoardSetpoint& in, wmr_msg& out) {
  out.id = WMR_MSG_BOARD_SETPOINT;
  wmr_board_setpoint& w = out.u.board_setpoint;
  w.answers = in.answers;
  w.status = in.status;
  EncodeStatus s =
      Quantise(in.wheel_speed_right_rad_s, kWheelSpeedLsbRadS, kSetpoint, w.wheel_right_mrad_s);
  s = Worse(
      s, Quantise(in.wheel_speed_left_rad_s, kWheelSpeedLsbRadS, kSetpoint, w.wheel_left_mrad_s));
  s = Worse(s, Quantise(in.torch_rate_m_s, kTorchRateLsbMS, kSetpoint, w.torch_rate_2um_s));
  s = Worse(s, Quantise(in.s1_m_s, kS1LsbMS, kMeasured, w.s1_100um_s));
  s = Worse(s, Quantise(in.s2_rad_s, kS2LsbRadS, kMeasured, w.s2_mrad_s));
  s = Worse(s, Quantise(in.e1_m, kErrorLengthLsbM, kMeasured, w.e1_10um));
  s = Worse(s, Quantise(in.e2_m, kErrorLengthLsbM, kMeasured, w.e2_10um));
  s = Worse(s, Quantise(in.e3_rad, kErrorAngleLsbRad, kMeasured, w.e3_100urad));
  return s;
}

EncodeStatus Fill(const Heartbeat& in, wmr_msg& out) {
  out.id = WMR_MSG_HEARTBEAT;
  out.u.heartbeat = {in.cycle, in.status, in.faults};
  return EncodeStatus::kOk;
}

EncodeStatus Fill(const Fault& in, wmr_msg& out) {
  out.id = WMR_MSG_FAULT;
  out.u.fault = {in.reason, in.detail, in.cycle};
  return EncodeStatus::kOk;
}

EncodeStatus Fill(const Estop& in, wmr_msg& out) {
  out.id = WMR_MSG_ESTOP;
  out.u.fault = {in.reason, in.detail, in.cycle};
  return EncodeStatus::kOk;
}

EncodeStatus Fill(const ParamSet& in, wmr_msg& out) {
  out.id = WMR_MSG_PARAM_SET;
  out.u.param_set = {in.request_id, in.apply_seq, in.param_id,
                     static_cast<std::uint8_t>(in.more ? WMR_PARAM_MORE : 0u), in.value};
  return EncodeStatus::kOk;
}

EncodeStatus Fill(const ParamAck& in, wmr_msg& out) {
  out.id = WMR_MSG_PARAM_ACK;
  out.u.param_ack = {in.request_id, in.status,
                     static_cast<std::uint8_t>(in.duplicate ? WMR_PARAM_ACK_DUPLICATE : 0u),
                     in.applied_seq, in.answers};
  return EncodeStatus::kOk;
}

}  // namespace

const char* ToString(EncodeStatus status) {
  switch (status) {
    case EncodeStatus::kOk:
      return "ok";
    case EncodeStatus::kSaturated:
      return "saturated";
    case EncodeStatus::kOutOfRange:
      return "out of range";
    case EncodeStatus::kNotFinite:
      return "not finite";
    case EncodeStatus::kInvalidField:
      return "invalid field";
  }
  return "unknown";
}

EncodeStatus ToWire(const Message& message, wmr_msg& out) {
  out = wmr_msg{};
  out.version = WMR_LINK_VERSION;
  out.seq = message.seq;
  return std::visit([&out](const auto& payload) { return Fill(payload, out); }, message.payload);
}

Message FromWire(const wmr_msg& wire) {
  Message m;
  m.seq = wire.seq;
  switch (wire.id) {
    case WMR_MSG_HELLO: {
      const wmr_hello& w = wire.u.hello;
      m.payload = Hello{static_cast<Role>(w.role), w.period_ms, w.nonce};
      break;
    }
    case WMR_MSG_HELLO_ACK: {
      const wmr_hello_ack& w = wire.u.hello_ack;
      m.payload = HelloAck{
          w.board_id, w.fw_version, w.capabilities, w.nonce, static_cast<Role>(w.role), w.result};
      break;
    }
    case WMR_MSG_SENSOR_REPORT: {
      const wmr_sensor_report& w = wire.u.sensor_report;
      m.payload = SensorReport{w.adc_linear,
                               w.adc_rotary,
                               w.wheel_right_mrad_s * kWheelSpeedLsbRadS,
                               w.wheel_left_mrad_s * kWheelSpeedLsbRadS,
                               w.torch_length_10um * kTorchLengthLsbM,
                               w.status,
                               w.faults,
                               w.cycle};
      break;
    }
    case WMR_MSG_SETPOINT: {
      const wmr_setpoint& w = wire.u.setpoint;
      m.payload = Setpoint{
          w.wheel_right_mrad_s * kWheelSpeedLsbRadS, w.wheel_left_mrad_s * kWheelSpeedLsbRadS,
          w.torch_rate_2um_s * kTorchRateLsbMS, w.answers, (w.flags & WMR_SETPOINT_ENABLE) != 0};
      break;
    }
    case WMR_MSG_SIM_SENSOR: {
      const wmr_sim_sensor& w = wire.u.sim_sensor;
      m.payload = SimSensor{w.adc_linear,
                            w.adc_rotary,
                            w.wheel_right_mrad_s * kWheelSpeedLsbRadS,
                            w.wheel_left_mrad_s * kWheelSpeedLsbRadS,
                            w.torch_length_10um * kTorchLengthLsbM,
                            w.omega_ref_100urad_s * kOmegaRefLsbRadS};
      break;
    }
    case WMR_MSG_BOARD_SETPOINT: {
      const wmr_board_setpoint& w = wire.u.board_setpoint;
      m.payload = BoardSetpoint{w.wheel_right_mrad_s * kWheelSpeedLsbRadS,
                                w.wheel_left_mrad_s * kWheelSpeedLsbRadS,
                                w.torch_rate_2um_s * kTorchRateLsbMS,
                                w.s1_100um_s * kS1LsbMS,
                                w.s2_mrad_s * kS2LsbRadS,
                                w.e1_10um * kErrorLengthLsbM,
                                w.e2_10um * kErrorLengthLsbM,
                                w.e3_100urad * kErrorAngleLsbRad,
                                w.answers,
                                w.status};
      break;
    }
    case WMR_MSG_HEARTBEAT: {
      const wmr_heartbeat& w = wire.u.heartbeat;
      m.payload = Heartbeat{w.cycle, w.status, w.faults};
      break;
    }
    case WMR_MSG_FAULT:
      m.payload = Fault{wire.u.fault.reason, wire.u.fault.detail, wire.u.fault.cycle};
      break;
    case WMR_MSG_ESTOP:
      m.payload = Estop{wire.u.fault.reason, wire.u.fault.detail, wire.u.fault.cycle};
      break;
    case WMR_MSG_PARAM_SET: {
      const wmr_param_set& w = wire.u.param_set;
      m.payload =
          ParamSet{w.request_id, w.apply_seq, w.param_id, (w.flags & WMR_PARAM_MORE) != 0, w.value};
      break;
    }
    case WMR_MSG_PARAM_ACK: {
      const wmr_param_ack& w = wire.u.param_ack;
      m.payload = ParamAck{w.request_id, w.status, (w.flags & WMR_PARAM_ACK_DUPLICATE) != 0,
                           w.applied_seq, w.answers};
      break;
    }
    default:
      // Precondition violated (the decoder never delivers an unknown id): a default Message.
      break;
  }
  return m;
}

EncodeStatus EncodeTo(const Message& message, std::vector<std::uint8_t>& out) {
  wmr_msg wire;
  const EncodeStatus status = ToWire(message, wire);
  if (!IsEncoded(status)) {
    return status;
  }
  std::uint8_t frame[kMaxEncodedFrame];
  std::size_t len = 0;
  if (wmr_link_encode(&wire, frame, sizeof(frame), &len) != WMR_LINK_MSG_READY) {
    // Only reachable if ToWire and wmr_link_validate disagree on a range: refuse, do not send.
    return EncodeStatus::kOutOfRange;
  }
  out.insert(out.end(), frame, frame + len);
  return status;
}

std::vector<std::uint8_t> Encode(const Message& message) {
  std::vector<std::uint8_t> out;
  out.reserve(kMaxEncodedFrame);
  if (!IsEncoded(EncodeTo(message, out))) {
    out.clear();
  }
  return out;
}

}  // namespace wmr::serial
