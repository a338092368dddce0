#include "wmr/codec/parameter.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace wmr::codec {
namespace {

TEST(ParameterCodec, RequestRoundTrip) {
  control::ParameterChange c =
      control::ParseScheduledChange("1234:controller.gains.k1=2.5,controller.switching=sgn");
  c.request_id = 0xfeedbeef01ull;
  const msg::ParameterRequest m = ToParameterRequestMsg(c, 3, "wmr-controller", 99);
  EXPECT_EQ(m.robot_id(), 3);
  EXPECT_EQ(m.process().to_string(), "wmr-controller");
  EXPECT_TRUE(m.has_apply_seq());
  EXPECT_EQ(m.apply_seq(), 1234u);
  const control::ParameterChange back = ToParameterChange(m);
  EXPECT_EQ(back.request_id, c.request_id);
  EXPECT_EQ(control::FormatScheduledChange(back), control::FormatScheduledChange(c));

  c.at_seq.reset();
  EXPECT_FALSE(ToParameterChange(ToParameterRequestMsg(c, 3, "wmr-controller", 0)).at_seq);
}

TEST(ParameterCodec, TooLongForTheWireIsRefusedNotCut) {
  control::ParameterChange c;
  c.assignments = {{"controller.gains.k1", std::string(65, '1')}};
  EXPECT_THROW(ToParameterRequestMsg(c, 1, "wmr-controller", 0), std::invalid_argument);
  c.assignments = {{std::string(64, 'a'), "1"}};  // exactly the bound: kept whole
  EXPECT_EQ(ToParameterChange(ToParameterRequestMsg(c, 1, "wmr-controller", 0)).assignments[0].name,
            std::string(64, 'a'));
  c.assignments.assign(control::kMaxAssignmentsPerChange + 1, {"controller.gains.k1", "1"});
  EXPECT_THROW(ToParameterRequestMsg(c, 1, "wmr-controller", 0), std::invalid_argument);
}

TEST(ParameterCodec, AnswerCarriesTheReasonByNumber) {
  control::ChangeOutcome o;
  o.request_id = 5;
  o.state = control::ChangeState::kRejected;
  o.verdict = {control::ParameterProblem::kNotFinite, "controller.gains.k3", "k3 is nan"};
  msg::ParameterAnswer a = ToParameterAnswerMsg(o, 1, "wmr-controller", 1.5, 7);
  EXPECT_EQ(a.outcome(), msg::PARAMETER_REJECTED);
  EXPECT_EQ(a.reason(), msg::PARAMETER_NOT_FINITE);
  EXPECT_STREQ(ReasonName(a.reason()), "not finite");
  EXPECT_EQ(a.name().to_string(), "controller.gains.k3");
  EXPECT_EQ(a.applied_t_s(), 0.0);
  // Every problem maps onto the reason of the same name.
  const std::pair<control::ParameterProblem, msg::ParameterReason> pairs[] = {
      {control::ParameterProblem::kNone, msg::PARAMETER_OK},
      {control::ParameterProblem::kUnknownName, msg::PARAMETER_UNKNOWN_NAME},
      {control::ParameterProblem::kOutOfRange, msg::PARAMETER_OUT_OF_RANGE},
      {control::ParameterProblem::kNotFinite, msg::PARAMETER_NOT_FINITE},
      {control::ParameterProblem::kWrongType, msg::PARAMETER_WRONG_TYPE},
      {control::ParameterProblem::kMalformed, msg::PARAMETER_MALFORMED},
      {control::ParameterProblem::kTooLate, msg::PARAMETER_TOO_LATE},
      {control::ParameterProblem::kInvalid, msg::PARAMETER_INVALID},
      {control::ParameterProblem::kNotSupported, msg::PARAMETER_NOT_SUPPORTED},
      {control::ParameterProblem::kNoAnswer, msg::PARAMETER_NO_ANSWER}};
  for (const auto& [problem, reason] : pairs) {
    o.verdict.problem = problem;
    EXPECT_EQ(ToParameterAnswerMsg(o, 1, "p", 0, 0).reason(), reason);
  }
  o.state = control::ChangeState::kApplied;
  o.seq = 42;
  o.verdict = {};
  o.verdict.message = std::string(400, 'x');
  a = ToParameterAnswerMsg(o, 1, "wmr-controller", 0.42, 7);
  EXPECT_EQ(a.outcome(), msg::PARAMETER_APPLIED);
  EXPECT_EQ(a.applied_seq(), 42u);
  EXPECT_EQ(a.applied_t_s(), 0.42);
  EXPECT_EQ(a.message().size(), 256u);
}

}  // namespace
}  // namespace wmr::codec
