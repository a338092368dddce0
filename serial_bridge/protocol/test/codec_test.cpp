// SI <-> fixed point: round trips within the quantisation, saturation, refusal of NaN and
// out-of-range set-points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "wmr/serial/codec.h"
#include "wmr/serial/stream_decoder.h"

namespace wmr::serial {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// SI -> wire -> bytes -> wire -> SI through the public API.
Message RoundTrip(const Message& m) {
  const std::vector<std::uint8_t> bytes = Encode(m);
  EXPECT_FALSE(bytes.empty());
  StreamDecoder decoder;
  const std::vector<Message> out = decoder.Push(bytes);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(decoder.counters().rejected_frames(), 0u);
  return out.empty() ? Message{} : out[0];
}

// Within half an LSB (plus rounding noise of the division).
void ExpectQuantised(double sent, double got, double lsb) {
  EXPECT_LE(std::abs(sent - got), 0.5 * lsb * (1 + 1e-9)) << "sent " << sent << " got " << got;
}

class Uniform {
 public:
  explicit Uniform(unsigned seed) : rng_(seed) {}
  double operator()(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  std::uint16_t Adc() { return std::uniform_int_distribution<std::uint16_t>(0, 1023)(rng_); }
  std::uint8_t U8() { return static_cast<std::uint8_t>(rng_() & 0xFF); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(rng_() & 0xFFFF); }

 private:
  std::mt19937 rng_;
};

// The robot's working ranges (MODEL.md, task brief): they must encode without saturation.
constexpr double kWheel = 20.0;                     // rad/s
constexpr double kTorchRate = 0.05;                 // m/s
constexpr double kTorchLength = 0.4;                // m
constexpr double kErrLen = 0.05;                    // m
constexpr double kErrAngle = std::numbers::pi / 4;  // rad

TEST(CodecGolden, SetpointBytes) {
  // +1.5 rad/s, -1.5 rad/s, +1 mm/s, answers 0x2A, enabled: little-endian fields.
  Message sp{7, Setpoint{1.5, -1.5, 0.001, 0x2A, true}};
  const std::vector<std::uint8_t> expected = {0x00, 0x0F, 0x01, 0x11, 0x07, 0x08, 0xDC, 0x05, 0x24,
                                              0xFA, 0xF4, 0x01, 0x2A, 0x01, 0xB0, 0xD9, 0x00};
  EXPECT_EQ(Encode(sp), expected);
}

TEST(CodecRoundTrip, SensorReport) {
  Uniform u(11);
  for (int i = 0; i < 2000; ++i) {
    const SensorReport s{
        u.Adc(), u.Adc(), u(-kWheel, kWheel), u(-kWheel, kWheel), u(0, kTorchLength), u.U8(),
        u.U8(),  u.U16()};
    const Message back = RoundTrip({u.U8(), s});
    const auto& r = std::get<SensorReport>(back.payload);
    EXPECT_EQ(r.adc_linear, s.adc_linear);
    EXPECT_EQ(r.adc_rotary, s.adc_rotary);
    ExpectQuantised(s.wheel_speed_right_rad_s, r.wheel_speed_right_rad_s, kWheelSpeedLsbRadS);
    ExpectQuantised(s.wheel_speed_left_rad_s, r.wheel_speed_left_rad_s, kWheelSpeedLsbRadS);
    ExpectQuantised(s.torch_length_m, r.torch_length_m, kTorchLengthLsbM);
    EXPECT_EQ(r.status, s.status);
    EXPECT_EQ(r.faults, s.faults);
    EXPECT_EQ(r.cycle, s.cycle);
  }
}

TEST(CodecRoundTrip, Setpoint) {
  Uniform u(12);
  for (int i = 0; i < 2000; ++i) {
    const Setpoint s{u(-kWheel, kWheel), u(-kWheel, kWheel), u(-kTorchRate, kTorchRate), u.U8(),
                     (i & 1) != 0};
    const Message sent{u.U8(), s};
    const Message back = RoundTrip(sent);
    EXPECT_EQ(back.seq, sent.seq);
    const auto& r = std::get<Setpoint>(back.payload);
    ExpectQuantised(s.wheel_speed_right_rad_s, r.wheel_speed_right_rad_s, kWheelSpeedLsbRadS);
    ExpectQuantised(s.wheel_speed_left_rad_s, r.wheel_speed_left_rad_s, kWheelSpeedLsbRadS);
    ExpectQuantised(s.torch_rate_m_s, r.torch_rate_m_s, kTorchRateLsbMS);
    EXPECT_EQ(r.answers, s.answers);
    EXPECT_EQ(r.enable, s.enable);
  }
}

TEST(CodecRoundTrip, SimSensor) {
  Uniform u(13);
  for (int i = 0; i < 2000; ++i) {
    const SimSensor s{u.Adc(), u.Adc(), u(-kWheel, kWheel), u(-kWheel, kWheel), u(0, kTorchLength),
                      u(-3, 3)};
    const Message back = RoundTrip({0, s});
    const auto& r = std::get<SimSensor>(back.payload);
    EXPECT_EQ(r.adc_linear, s.adc_linear);
    EXPECT_EQ(r.adc_rotary, s.adc_rotary);
    ExpectQuantised(s.wheel_speed_right_rad_s, r.wheel_speed_right_rad_s, kWheelSpeedLsbRadS);
    ExpectQuantised(s.wheel_speed_left_rad_s, r.wheel_speed_left_rad_s, kWheelSpeedLsbRadS);
    ExpectQuantised(s.torch_length_m, r.torch_length_m, kTorchLengthLsbM);
    ExpectQuantised(s.omega_ref_rad_s, r.omega_ref_rad_s, kOmegaRefLsbRadS);
  }
}

TEST(CodecRoundTrip, BoardSetpoint) {
  Uniform u(14);
  for (int i = 0; i < 2000; ++i) {
    const BoardSetpoint s{u(-kWheel, kWheel),
                          u(-kWheel, kWheel),
                          u(-kTorchRate, kTorchRate),
                          u(-3, 3),
                          u(-30, 30),
                          u(-kErrLen, kErrLen),
                          u(-kErrLen, kErrLen),
                          u(-kErrAngle, kErrAngle),
                          u.U8(),
                          u.U8()};
    const Message back = RoundTrip({0, s});
    const auto& r = std::get<BoardSetpoint>(back.payload);
    ExpectQuantised(s.wheel_speed_right_rad_s, r.wheel_speed_right_rad_s, kWheelSpeedLsbRadS);
    ExpectQuantised(s.wheel_speed_left_rad_s, r.wheel_speed_left_rad_s, kWheelSpeedLsbRadS);
    ExpectQuantised(s.torch_rate_m_s, r.torch_rate_m_s, kTorchRateLsbMS);
    ExpectQuantised(s.s1_m_s, r.s1_m_s, kS1LsbMS);
    ExpectQuantised(s.s2_rad_s, r.s2_rad_s, kS2LsbRadS);
    ExpectQuantised(s.e1_m, r.e1_m, kErrorLengthLsbM);
    ExpectQuantised(s.e2_m, r.e2_m, kErrorLengthLsbM);
    ExpectQuantised(s.e3_rad, r.e3_rad, kErrorAngleLsbRad);
    EXPECT_EQ(r.answers, s.answers);
    EXPECT_EQ(r.status, s.status);
  }
}

TEST(CodecRoundTrip, IntegerMessagesAreExact) {
  const std::vector<Message> messages = {
      {1, Hello{Role::kRobot, 10, 0xBEEF}},
      {2, Hello{Role::kController, 10, 0x0000}},
      {3, HelloAck{0x01, 3, WMR_CAP_ROLE_ROBOT | WMR_CAP_SWITCH_SAT, 0xBEEF, Role::kRobot,
                   WMR_HELLO_OK}},
      {4, HelloAck{0x01, 3, 0, 0x1234, Role::kNone, WMR_HELLO_ROLE_UNSUPPORTED}},
      {5, Heartbeat{0xFFFF, WMR_STATUS_LINK_OK, WMR_FAULT_I2C}},
      {6, Fault{WMR_REASON_SERVO, 3, 0x0102}},
      {7, Estop{WMR_REASON_OPERATOR, 0, 0x0000}},
      {8, Estop{0xEE, 0xEE, 0xEEEE}},  // unknown reasons still stop
  };
  for (const Message& m : messages) EXPECT_EQ(RoundTrip(m), m);
}

TEST(CodecRoundTrip, WireGridValuesAreExact) {
  // Values already on the grid survive SI -> wire -> SI unchanged (bit-exact doubles).
  wmr_msg w{};
  w.id = WMR_MSG_SETPOINT;
  w.u.setpoint = {-32768, 32767, -1, 0, WMR_SETPOINT_ENABLE};
  const Message m = FromWire(w);
  EXPECT_EQ(RoundTrip(m), m);
}

TEST(CodecRange, RobotRangesEncodeWithoutSaturation) {
  wmr_msg w;
  EXPECT_EQ(ToWire({0, Setpoint{kWheel, -kWheel, kTorchRate, 0, true}}, w), EncodeStatus::kOk);
  EXPECT_EQ(ToWire({0, Setpoint{-kWheel, kWheel, -kTorchRate, 0, true}}, w), EncodeStatus::kOk);
  EXPECT_EQ(ToWire({0, SensorReport{1023, 0, kWheel, -kWheel, kTorchLength, 0, 0, 0}}, w),
            EncodeStatus::kOk);
  EXPECT_EQ(ToWire({0, BoardSetpoint{kWheel, -kWheel, kTorchRate, 3.0, 30.0, kErrLen, -kErrLen,
                                     kErrAngle, 0, 0}},
                   w),
            EncodeStatus::kOk);
}

TEST(CodecRange, SetpointNaNAndInfinityAreRefused) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int field = 0; field < 3; ++field) {
      Setpoint s{1.0, 1.0, 0.001, 0, true};
      (field == 0   ? s.wheel_speed_right_rad_s
       : field == 1 ? s.wheel_speed_left_rad_s
                    : s.torch_rate_m_s) = bad;
      std::vector<std::uint8_t> out = {0xAA};
      EXPECT_EQ(EncodeTo({0, s}, out), EncodeStatus::kNotFinite);
      EXPECT_EQ(out, std::vector<std::uint8_t>{0xAA});  // nothing appended
      EXPECT_TRUE(Encode({0, s}).empty());
    }
  }
}

TEST(CodecRange, SetpointBeyondTheWireIsRefusedNotClipped) {
  wmr_msg w;
  // The wire's last codes are exact limits; one LSB beyond is refused.
  EXPECT_EQ(ToWire({0, Setpoint{32.767, -32.768, 0, 0, true}}, w), EncodeStatus::kOk);
  EXPECT_EQ(w.u.setpoint.wheel_right_mrad_s, 32767);
  EXPECT_EQ(w.u.setpoint.wheel_left_mrad_s, -32768);
  EXPECT_EQ(ToWire({0, Setpoint{32.768, 0, 0, 0, true}}, w), EncodeStatus::kOutOfRange);
  EXPECT_EQ(ToWire({0, Setpoint{0, -32.77, 0, 0, true}}, w), EncodeStatus::kOutOfRange);
  EXPECT_EQ(ToWire({0, Setpoint{0, 0, 0.0656, 0, true}}, w), EncodeStatus::kOutOfRange);
  EXPECT_TRUE(Encode({0, Setpoint{1e9, 0, 0, 0, true}}).empty());
  EXPECT_TRUE(Encode({0, BoardSetpoint{0, 0, -0.1, 0, 0, 0, 0, 0, 0, 0}}).empty());
}

TEST(CodecRange, MeasurementsSaturate) {
  wmr_msg w;
  EXPECT_EQ(ToWire({0, SensorReport{0, 0, 40.0, -40.0, 0.7, 0, 0, 0}}, w),
            EncodeStatus::kSaturated);
  EXPECT_EQ(w.u.sensor_report.wheel_right_mrad_s, 32767);
  EXPECT_EQ(w.u.sensor_report.wheel_left_mrad_s, -32768);
  EXPECT_EQ(w.u.sensor_report.torch_length_10um, 65535);
  EXPECT_EQ(ToWire({0, SimSensor{0, 0, 0, 0, -0.001, 10.0}}, w), EncodeStatus::kSaturated);
  EXPECT_EQ(w.u.sim_sensor.torch_length_10um, 0);
  EXPECT_EQ(w.u.sim_sensor.omega_ref_100urad_s, 32767);
  // Saturated measurements are still sent.
  EXPECT_FALSE(Encode({0, SensorReport{0, 0, 40.0, 0, 0, 0, 0, 0}}).empty());
}

TEST(CodecRange, DiagnosticsSaturateButSetpointsDoNot) {
  wmr_msg w;
  EXPECT_EQ(ToWire({0, BoardSetpoint{1, 1, 0, 99.0, -99.0, 1.0, -1.0, 4.0, 0, 0}}, w),
            EncodeStatus::kSaturated);
  EXPECT_EQ(w.u.board_setpoint.s1_100um_s, 32767);
  EXPECT_EQ(w.u.board_setpoint.s2_mrad_s, -32768);
  EXPECT_EQ(w.u.board_setpoint.e3_100urad, 32767);
  // A saturated diagnostic does not hide a refused set-point: the worst status wins.
  EXPECT_EQ(ToWire({0, BoardSetpoint{40, 1, 0, 99.0, 0, 0, 0, 0, 0, 0}}, w),
            EncodeStatus::kOutOfRange);
}

TEST(CodecRange, NaNIsRefusedInMeasurementsToo) {
  wmr_msg w;
  EXPECT_EQ(ToWire({0, SensorReport{0, 0, kNaN, 0, 0, 0, 0, 0}}, w), EncodeStatus::kNotFinite);
  EXPECT_EQ(ToWire({0, SimSensor{0, 0, 0, 0, 0, kNaN}}, w), EncodeStatus::kNotFinite);
  EXPECT_EQ(ToWire({0, BoardSetpoint{0, 0, 0, kNaN, 0, 0, 0, 0, 0, 0}}, w),
            EncodeStatus::kNotFinite);
  EXPECT_TRUE(Encode({0, SimSensor{0, 0, kInf, 0, 0, 0}}).empty());
}

TEST(CodecRange, RawAdcAbove1023IsRefused) {
  wmr_msg w;
  EXPECT_EQ(ToWire({0, SensorReport{1024, 0, 0, 0, 0, 0, 0, 0}}, w), EncodeStatus::kOutOfRange);
  EXPECT_EQ(ToWire({0, SimSensor{0, 0xFFFF, 0, 0, 0, 0}}, w), EncodeStatus::kOutOfRange);
}

TEST(CodecRange, HelloRoleMustBeKnown) {
  wmr_msg w;
  EXPECT_EQ(ToWire({0, Hello{Role::kNone, 10, 0}}, w), EncodeStatus::kInvalidField);
  EXPECT_EQ(ToWire({0, Hello{static_cast<Role>(7), 10, 0}}, w), EncodeStatus::kInvalidField);
}

TEST(CodecRange, RoundsToNearest) {
  wmr_msg w;
  ASSERT_EQ(ToWire({0, Setpoint{0.0004, 0.0006, -0.0000011, 0, true}}, w), EncodeStatus::kOk);
  EXPECT_EQ(w.u.setpoint.wheel_right_mrad_s, 0);
  EXPECT_EQ(w.u.setpoint.wheel_left_mrad_s, 1);
  EXPECT_EQ(w.u.setpoint.torch_rate_2um_s, -1);
}

TEST(CodecStatus, Names) {
  EXPECT_STREQ(ToString(EncodeStatus::kNotFinite), "not finite");
  EXPECT_TRUE(IsEncoded(EncodeStatus::kSaturated));
  EXPECT_FALSE(IsEncoded(EncodeStatus::kOutOfRange));
}

}  // namespace
}  // namespace wmr::serial
