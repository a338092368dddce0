#pragma once
// Translation between the DDS types (idl/wmr.idl) and the functional core's types, apart from
// transport: these functions create no participant and do no I/O. Doubles cross unchanged, so a
// lockstep session computes exactly what the in-process runner does.

#include <cstdint>

#include "wmr/model/command.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/msg/wmr.h"

namespace wmr::codec {

msg::SensorSample ToSensorSample(const model::Measurement& m, std::uint16_t robot_id,
                                 std::int64_t stamp_ns);
model::Measurement ToMeasurement(const msg::SensorSample& s);

/// `answers_seq` is the seq of the SensorSample the command answers.
msg::Command ToCommandMsg(const model::Command& c, std::uint16_t robot_id,
                          std::uint64_t answers_seq, std::int64_t stamp_ns);
/// An unknown mode value (a corrupted or foreign sample) maps to the safe command and sets
/// `*valid` to false; a non-finite field is left for model::IsFinite() to reject.
model::Command ToCommand(const msg::Command& c, bool* valid = nullptr);

}  // namespace wmr::codec
