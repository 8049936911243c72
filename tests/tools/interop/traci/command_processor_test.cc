#include "tools/interop/traci/command_processor.h"

#include <gtest/gtest.h>
#include <libsumo/TraCIConstants.h>

#include <random>
#include <set>
#include <string>
#include <vector>

#include "tests/tools/interop/traci/linear_backend.h"
#include "tests/tools/interop/traci/raw_client.h"
#include "tools/interop/traci/framing.h"

namespace utm::traci {
namespace {

using testing::GetVarContent;
using testing::LinearBackend;
using testing::MoveToXYContent;
using testing::ReadStatus;
using testing::SetParameterContent;
using testing::SimStepContent;
using testing::Status;
using testing::StatusesOf;
using testing::SubscribeContent;
using Action = CommandProcessor::Action;

class CommandProcessorTest : public ::testing::Test {
 protected:
  CommandProcessorTest() : backend_(5, 0.5), processor_(backend_, "test 1.0") {
    backend_.Step();  // d0 and d3 depart
  }

  /// Runs one message with a single command; returns the response body.
  Writer Run(int id, const Writer& content, Action expected = Action::kReply) {
    Writer body;
    AppendCommand(body, id, content.bytes());
    Writer out;
    last_ = processor_.ProcessMessage(session_, body.bytes(), &out);
    EXPECT_EQ(last_.action, expected);
    return out;
  }

  LinearBackend backend_;
  CommandProcessor processor_;
  ClientSession session_;
  CommandProcessor::Outcome last_;
};

TEST_F(CommandProcessorTest, VersionAnswersTraci20) {
  const Writer out = Run(libsumo::CMD_GETVERSION, Writer());
  Reader r(out.bytes());
  const auto status = ReadStatus(r);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->result, libsumo::RTYPE_OK);
  EXPECT_EQ(r.UByte(), 1 + 1 + 4 + 4 + 8);
  EXPECT_EQ(r.UByte(), libsumo::CMD_GETVERSION);
  EXPECT_EQ(r.Int(), 20);
  EXPECT_EQ(r.String(), "test 1.0");
  EXPECT_TRUE(r.at_end());
}

TEST_F(CommandProcessorTest, Position3DResponseLayout) {
  const Writer out =
      Run(libsumo::CMD_GET_VEHICLE_VARIABLE, GetVarContent(libsumo::VAR_POSITION3D, "d3"));
  Reader r(out.bytes());
  ASSERT_EQ(ReadStatus(r)->result, libsumo::RTYPE_OK);
  r.UByte();  // length
  EXPECT_EQ(r.UByte(), libsumo::RESPONSE_GET_VEHICLE_VARIABLE);
  EXPECT_EQ(r.UByte(), libsumo::VAR_POSITION3D);
  EXPECT_EQ(r.String(), "d3");
  EXPECT_EQ(r.UByte(), libsumo::POSITION_3D);
  const Vec3 p = LinearBackend::StartOf(3);
  EXPECT_EQ(r.Double(), p.x());
  EXPECT_EQ(r.Double(), p.y());
  EXPECT_EQ(r.Double(), p.z());
  EXPECT_TRUE(r.at_end());
}

TEST_F(CommandProcessorTest, ErrorsAndUnsupportedVariables) {
  {
    const Writer out =
        Run(libsumo::CMD_GET_VEHICLE_VARIABLE, GetVarContent(libsumo::VAR_SPEED, "d1"));
    Reader r(out.bytes());
    const auto s = ReadStatus(r);
    EXPECT_EQ(s->result, libsumo::RTYPE_ERR);  // d1 departs in step 2
    EXPECT_NE(s->description.find("d1"), std::string::npos);
    EXPECT_TRUE(r.at_end());
  }
  {
    const Writer out =
        Run(libsumo::CMD_GET_VEHICLE_VARIABLE, GetVarContent(libsumo::VAR_ACCELERATION, "d0"));
    Reader r(out.bytes());
    EXPECT_EQ(ReadStatus(r)->result, libsumo::RTYPE_NOTIMPLEMENTED);
  }
  {
    const Writer out = Run(0x13, Writer());  // an unknown command id
    Reader r(out.bytes());
    const auto s = ReadStatus(r);
    EXPECT_EQ(s->id, 0x13);
    EXPECT_EQ(s->result, libsumo::RTYPE_NOTIMPLEMENTED);
  }
}

TEST_F(CommandProcessorTest, UnknownCommandDoesNotStopTheMessage) {
  Writer body;
  AppendCommand(body, 0x55, std::vector<std::uint8_t>{1, 2, 3});
  AppendCommand(body, libsumo::CMD_GET_SIM_VARIABLE, GetVarContent(libsumo::VAR_TIME, "").bytes());
  Writer out;
  processor_.ProcessMessage(session_, body.bytes(), &out);
  Reader r(out.bytes());
  EXPECT_EQ(ReadStatus(r)->result, libsumo::RTYPE_NOTIMPLEMENTED);
  EXPECT_EQ(ReadStatus(r)->result, libsumo::RTYPE_OK);
  r.UByte();
  EXPECT_EQ(r.UByte(), libsumo::RESPONSE_GET_SIM_VARIABLE);
  r.UByte();
  r.String();
  EXPECT_EQ(r.TypedDouble(), 0.5);
}

TEST_F(CommandProcessorTest, SimulationStepTargets) {
  Run(libsumo::CMD_SIMSTEP, SimStepContent(0.0), Action::kStep);
  EXPECT_DOUBLE_EQ(last_.target_time, 1.0);
  Run(libsumo::CMD_SIMSTEP, SimStepContent(0.2), Action::kStep);  // in the past: no step
  EXPECT_TRUE(processor_.Reached(last_.target_time));
  EXPECT_FALSE(processor_.Reached(1.0));
  Run(libsumo::CMD_SIMSTEP, SimStepContent(7.0), Action::kStep);
  EXPECT_DOUBLE_EQ(last_.target_time, 7.0);
  // Truncated double: error, no step.
  Writer bad;
  bad.Int(0);
  const Writer r_out = Run(libsumo::CMD_SIMSTEP, bad);
  Reader r(r_out.bytes());
  EXPECT_EQ(ReadStatus(r)->result, libsumo::RTYPE_ERR);
}

TEST_F(CommandProcessorTest, CommandsAfterAStepRunAfterIt) {
  Writer body;
  AppendCommand(body, libsumo::CMD_SIMSTEP, SimStepContent(0).bytes());
  AppendCommand(body, libsumo::CMD_GET_SIM_VARIABLE, GetVarContent(libsumo::VAR_TIME, "").bytes());
  Writer out;
  ASSERT_EQ(processor_.ProcessMessage(session_, body.bytes(), &out).action, Action::kStep);
  EXPECT_EQ(out.size(), 0u);
  backend_.Step();
  EXPECT_EQ(processor_.ResumeAfterStep(session_, &out).action, Action::kReply);
  Reader r(out.bytes());
  EXPECT_EQ(ReadStatus(r)->id, libsumo::CMD_SIMSTEP);
  EXPECT_EQ(r.Int(), 0);  // no subscriptions
  EXPECT_EQ(ReadStatus(r)->result, libsumo::RTYPE_OK);
  r.UByte();
  r.UByte();
  r.UByte();
  r.String();
  EXPECT_EQ(r.TypedDouble(), 1.0);  // after the step
}

TEST_F(CommandProcessorTest, MoveToXYWithZExtensionAndExternalControl) {
  Writer move = MoveToXYContent("d0", 3.0, 4.0);
  const Writer r1_out = Run(libsumo::CMD_SET_VEHICLE_VARIABLE, move);
  Reader r1(r1_out.bytes());
  EXPECT_EQ(ReadStatus(r1)->result, libsumo::RTYPE_OK);
  EXPECT_EQ(backend_.Vehicle("d0")->position, Vec3(3.0, 4.0, 20.0));

  Writer eight;
  eight.UByte(libsumo::MOVE_TO_XY);
  eight.String("d0");
  eight.UByte(libsumo::TYPE_COMPOUND);
  eight.Int(8);
  eight.TypedString("");
  eight.TypedInt(0);
  eight.TypedDouble(1.0);
  eight.TypedDouble(2.0);
  eight.TypedDouble(90.0);
  eight.UByte(libsumo::TYPE_BYTE);
  eight.Byte(2);
  eight.TypedDouble(100.0);
  eight.TypedDouble(55.0);  // z
  const Writer r2_out = Run(libsumo::CMD_SET_VEHICLE_VARIABLE, eight);
  Reader r2(r2_out.bytes());
  EXPECT_EQ(ReadStatus(r2)->result, libsumo::RTYPE_OK);
  EXPECT_EQ(backend_.Vehicle("d0")->position, Vec3(1.0, 2.0, 55.0));
  EXPECT_EQ(backend_.Vehicle("d0")->angle, 90.0);

  Writer param;
  param.UByte(libsumo::VAR_PARAMETER);
  param.String("d0");
  param.UByte(libsumo::TYPE_COMPOUND);
  param.Int(2);
  param.TypedString("utm.external");
  param.TypedString("true");
  const Writer r3_out = Run(libsumo::CMD_SET_VEHICLE_VARIABLE, param);
  Reader r3(r3_out.bytes());
  EXPECT_EQ(ReadStatus(r3)->result, libsumo::RTYPE_OK);
  EXPECT_TRUE(backend_.IsExternallyControlled("d0"));
  backend_.Step();
  EXPECT_EQ(backend_.Vehicle("d0")->position, Vec3(1.0, 2.0, 55.0));  // holds

  Writer bad_value;
  bad_value.UByte(libsumo::VAR_PARAMETER);
  bad_value.String("d0");
  bad_value.UByte(libsumo::TYPE_COMPOUND);
  bad_value.Int(2);
  bad_value.TypedString("utm.external");
  bad_value.TypedString("maybe");
  const Writer r4_out = Run(libsumo::CMD_SET_VEHICLE_VARIABLE, bad_value);
  Reader r4(r4_out.bytes());
  EXPECT_EQ(ReadStatus(r4)->result, libsumo::RTYPE_ERR);
}

TEST_F(CommandProcessorTest, GenericParametersRoundTrip) {
  Writer set;
  set.UByte(libsumo::VAR_PARAMETER);
  set.String("d3");
  set.UByte(libsumo::TYPE_COMPOUND);
  set.Int(2);
  set.TypedString("colour");
  set.TypedString("red");
  Run(libsumo::CMD_SET_VEHICLE_VARIABLE, set);
  Writer get = GetVarContent(libsumo::VAR_PARAMETER, "d3");
  get.TypedString("colour");
  const Writer out = Run(libsumo::CMD_GET_VEHICLE_VARIABLE, get);
  Reader r(out.bytes());
  ASSERT_EQ(ReadStatus(r)->result, libsumo::RTYPE_OK);
  r.UByte();
  r.UByte();
  r.UByte();
  r.String();
  EXPECT_EQ(r.TypedString(), "red");
}

TEST_F(CommandProcessorTest, SubscriptionImmediateAndPerStepResults) {
  Writer sub;
  sub.Double(libsumo::INVALID_DOUBLE_VALUE);
  sub.Double(libsumo::INVALID_DOUBLE_VALUE);
  sub.String("d0");
  sub.UByte(2);
  sub.UByte(libsumo::VAR_POSITION3D);
  sub.UByte(libsumo::VAR_SPEED);
  const Writer out = Run(libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE, sub);
  Reader r(out.bytes());
  ASSERT_EQ(ReadStatus(r)->result, libsumo::RTYPE_OK);
  EXPECT_EQ(r.UByte(), 0);  // long form
  const std::int32_t length = r.Int();
  EXPECT_EQ(static_cast<std::size_t>(length), out.size() - (r.position() - 5));
  EXPECT_EQ(r.UByte(), libsumo::RESPONSE_SUBSCRIBE_VEHICLE_VARIABLE);
  EXPECT_EQ(r.String(), "d0");
  EXPECT_EQ(r.UByte(), 2);
  EXPECT_EQ(r.UByte(), libsumo::VAR_POSITION3D);
  EXPECT_EQ(r.UByte(), libsumo::RTYPE_OK);
  EXPECT_EQ(r.UByte(), libsumo::POSITION_3D);
  r.Skip(24);
  EXPECT_EQ(r.UByte(), libsumo::VAR_SPEED);
  EXPECT_EQ(r.UByte(), libsumo::RTYPE_OK);
  EXPECT_NEAR(r.TypedDouble(), LinearBackend::VelocityOf(0).norm(), 1e-12);
  EXPECT_TRUE(r.at_end());
  ASSERT_EQ(session_.subscriptions.size(), 1u);

  Writer step_out;
  Run(libsumo::CMD_SIMSTEP, SimStepContent(0), Action::kStep);
  backend_.Step();
  processor_.ResumeAfterStep(session_, &step_out);
  Reader s(step_out.bytes());
  ReadStatus(s);
  EXPECT_EQ(s.Int(), 1);
}

TEST_F(CommandProcessorTest, SubscriptionToUnknownVehicleOrVariableFails) {
  Writer sub;
  sub.Double(0);
  sub.Double(100);
  sub.String("d4");  // not departed yet
  sub.UByte(1);
  sub.UByte(libsumo::VAR_POSITION3D);
  const Writer r_out = Run(libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE, sub);
  Reader r(r_out.bytes());
  EXPECT_EQ(ReadStatus(r)->result, libsumo::RTYPE_ERR);
  Writer sub2;
  sub2.Double(0);
  sub2.Double(100);
  sub2.String("");
  sub2.UByte(1);
  sub2.UByte(0xEE);
  const Writer r2_out = Run(libsumo::CMD_SUBSCRIBE_SIM_VARIABLE, sub2);
  Reader r2(r2_out.bytes());
  EXPECT_EQ(ReadStatus(r2)->result, libsumo::RTYPE_ERR);
  EXPECT_TRUE(session_.subscriptions.empty());
}

TEST_F(CommandProcessorTest, SubscriptionDroppedWhenVehicleArrives) {
  Writer sub;
  sub.Double(libsumo::INVALID_DOUBLE_VALUE);
  sub.Double(libsumo::INVALID_DOUBLE_VALUE);
  sub.String("");
  sub.UByte(1);
  sub.UByte(libsumo::VAR_ARRIVED_VEHICLES_IDS);
  Run(libsumo::CMD_SUBSCRIBE_SIM_VARIABLE, sub);
  backend_.Step();  // d1 departs at step 2
  Writer vsub;
  vsub.Double(libsumo::INVALID_DOUBLE_VALUE);
  vsub.Double(libsumo::INVALID_DOUBLE_VALUE);
  vsub.String("d1");
  vsub.UByte(1);
  vsub.UByte(libsumo::VAR_SPEED);
  Run(libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE, vsub);
  ASSERT_EQ(session_.subscriptions.size(), 2u);
  while (backend_.Vehicle("d1")) backend_.Step();  // d1 arrives after 41 steps
  Writer out;
  processor_.ResumeAfterStep(session_, &out);
  Reader r(out.bytes());
  ReadStatus(r);
  EXPECT_EQ(r.Int(), 1);  // only the simulation subscription is left
  EXPECT_EQ(session_.subscriptions.size(), 1u);
}

TEST_F(CommandProcessorTest, SetOrderAndCloseAndMalformedFraming) {
  int seen = -1;
  session_.set_order = [&](int order, std::string*) {
    seen = order;
    return true;
  };
  const Writer r_out = Run(libsumo::CMD_SETORDER, testing::OrderContent(3));
  Reader r(r_out.bytes());
  EXPECT_EQ(ReadStatus(r)->result, libsumo::RTYPE_OK);
  EXPECT_EQ(seen, 3);
  Run(libsumo::CMD_CLOSE, Writer(), Action::kClose);
  const std::vector<std::uint8_t> broken{40, 0xa4, 1};
  Writer out;
  EXPECT_EQ(processor_.ProcessMessage(session_, broken, &out).action, Action::kReply);
  Reader r2(out.bytes());
  const auto s = ReadStatus(r2);
  EXPECT_EQ(s->id, 0xa4);
  EXPECT_EQ(s->result, libsumo::RTYPE_ERR);
}

TEST_F(CommandProcessorTest, RandomContentForKnownCommandsIsAnsweredNeverCrashes) {
  // Seeded fuzzing of the content parsers (run under UTM_SANITIZE for memory errors).
  const std::vector<int> ids{libsumo::CMD_GETVERSION,
                             libsumo::CMD_SIMSTEP,
                             libsumo::CMD_SETORDER,
                             libsumo::CMD_GET_VEHICLE_VARIABLE,
                             libsumo::CMD_GET_SIM_VARIABLE,
                             libsumo::CMD_SET_VEHICLE_VARIABLE,
                             libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE,
                             libsumo::CMD_SUBSCRIBE_SIM_VARIABLE};
  std::mt19937 rng(7);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  for (int i = 0; i < 20000; ++i) {
    Writer content;
    const int id = ids[static_cast<std::size_t>(uniform(0, static_cast<int>(ids.size()) - 1))];
    if (uniform(0, 1) == 0 && id != libsumo::CMD_SIMSTEP && id != libsumo::CMD_SETORDER) {
      content.UByte(uniform(0, 255));  // plausible prefix: variable + vehicle id
      content.String("d" + std::to_string(uniform(0, 5)));
    }
    const int n = uniform(0, 48);
    for (int k = 0; k < n; ++k) content.UByte(uniform(0, 255));
    Writer body;
    AppendCommand(body, id, content.bytes());
    Writer out;
    CommandProcessor::Outcome o = processor_.ProcessMessage(session_, body.bytes(), &out);
    if (o.action == Action::kStep) {
      if (!processor_.Reached(o.target_time)) backend_.Step();
      o = processor_.ResumeAfterStep(session_, &out);
    }
    Reader r(out.bytes());
    const auto status = ReadStatus(r);
    ASSERT_TRUE(status) << "command " << i;
    EXPECT_TRUE(status->result == libsumo::RTYPE_OK || status->result == libsumo::RTYPE_ERR ||
                status->result == libsumo::RTYPE_NOTIMPLEMENTED);
  }
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// A processor with small limits, so every one is reached by a few commands.
class CommandLimitsTest : public ::testing::Test {
 protected:
  static CommandLimits Small() {
    CommandLimits l;
    l.max_commands_per_message = 3;
    l.max_subscriptions = 2;
    l.max_string_bytes = 32;
    l.max_list_items = 6;
    l.max_parameter_bytes = 40;
    l.max_answer_bytes = 60;
    return l;
  }
  CommandLimitsTest() : backend_(5, 0.5), processor_(backend_, "test", Small()) {
    backend_.Step();  // d0 and d3 depart
  }

  /// Runs one message of `commands`; returns its answer (the message must not step).
  Writer RunAll(const std::vector<std::pair<int, Writer>>& commands) {
    Writer body;
    for (const auto& [id, content] : commands) AppendCommand(body, id, content.bytes());
    Writer out;
    EXPECT_EQ(processor_.ProcessMessage(session_, body.bytes(), &out).action, Action::kReply);
    return out;
  }
  Status RunOne(int id, const Writer& content) {
    const std::vector<Status> s = StatusesOf(RunAll({{id, content}}).bytes(), {id});
    return s.size() == 1 ? s[0] : Status{};
  }

  LinearBackend backend_;
  CommandProcessor processor_;
  ClientSession session_;
};

TEST_F(CommandLimitsTest, CommandsPastTheCapGetOneErrorAndTheRestIsSkipped) {
  constexpr int kGetSim = libsumo::CMD_GET_SIM_VARIABLE;
  const Writer time = GetVarContent(libsumo::VAR_TIME, "");
  const std::vector<Status> s = StatusesOf(
      RunAll({{kGetSim, time}, {kGetSim, time}, {kGetSim, time}, {kGetSim, time}, {kGetSim, time}})
          .bytes(),
      {kGetSim});
  ASSERT_EQ(s.size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(s[static_cast<std::size_t>(i)].result, libsumo::RTYPE_OK);
  EXPECT_EQ(s[3].result, libsumo::RTYPE_ERR);
  EXPECT_TRUE(Contains(s[3].description, "more than 3 commands")) << s[3].description;
  // The next message starts a new count.
  EXPECT_EQ(RunOne(kGetSim, time).result, libsumo::RTYPE_OK);
}

TEST_F(CommandLimitsTest, AnswerPastTheCapStopsTheMessage) {
  CommandLimits l = Small();
  l.max_commands_per_message = 100;
  CommandProcessor processor(backend_, "test", l);
  constexpr int kGetVeh = libsumo::CMD_GET_VEHICLE_VARIABLE;
  Writer body;
  for (int i = 0; i < 10; ++i) {
    AppendCommand(body, kGetVeh, GetVarContent(libsumo::VAR_POSITION3D, "d0").bytes());
  }
  Writer out;
  processor.ProcessMessage(session_, body.bytes(), &out);
  const std::vector<Status> s = StatusesOf(out.bytes(), {kGetVeh});
  // Each answer is 7 (status) + 34 (result) bytes: two fit under 60, the third is refused.
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[1].result, libsumo::RTYPE_OK);
  EXPECT_EQ(s[2].result, libsumo::RTYPE_ERR);
  EXPECT_TRUE(Contains(s[2].description, "reached 60 bytes")) << s[2].description;
}

TEST_F(CommandLimitsTest, OversizeStringsAndListsGetAnErrorStatus) {
  const std::string at_limit(32, 'x');
  const std::string over(33, 'x');
  const Status fits =
      RunOne(libsumo::CMD_GET_VEHICLE_VARIABLE, GetVarContent(libsumo::VAR_POSITION3D, at_limit));
  EXPECT_EQ(fits.result, libsumo::RTYPE_ERR);
  EXPECT_TRUE(Contains(fits.description, "is not known")) << fits.description;
  const Status id =
      RunOne(libsumo::CMD_GET_VEHICLE_VARIABLE, GetVarContent(libsumo::VAR_POSITION3D, over));
  EXPECT_EQ(id.result, libsumo::RTYPE_ERR);
  EXPECT_EQ(id.description,
            "Get Vehicle Variable: a string of 33 bytes is over the server's limit of 32 bytes.");

  const Status value =
      RunOne(libsumo::CMD_SET_VEHICLE_VARIABLE, SetParameterContent("d0", "k", over));
  EXPECT_EQ(value.result, libsumo::RTYPE_ERR);
  EXPECT_EQ(value.description,
            "setParameter: a string of 33 bytes is over the server's limit of 32 bytes.");
  EXPECT_TRUE(processor_.parameters().empty());

  Writer get_param = GetVarContent(libsumo::VAR_PARAMETER, "d0");
  get_param.TypedString(over);
  const Status key = RunOne(libsumo::CMD_GET_VEHICLE_VARIABLE, get_param);
  EXPECT_EQ(key.result, libsumo::RTYPE_ERR);
  EXPECT_TRUE(Contains(key.description, "a string of 33 bytes")) << key.description;

  Writer move = MoveToXYContent("d0", 1, 2);  // 6 items: at the limit
  EXPECT_EQ(RunOne(libsumo::CMD_SET_VEHICLE_VARIABLE, move).result, libsumo::RTYPE_OK);
  Writer seven;
  seven.UByte(libsumo::MOVE_TO_XY);
  seven.String("d0");
  seven.UByte(libsumo::TYPE_COMPOUND);
  seven.Int(7);
  const Status list = RunOne(libsumo::CMD_SET_VEHICLE_VARIABLE, seven);
  EXPECT_EQ(list.result, libsumo::RTYPE_ERR);
  EXPECT_EQ(list.description,
            "moveToXY: a compound of 7 items is over the server's limit of 6 items.");

  // A subscription stores its id and parameter keys: together at most max_string_bytes.
  Writer sub = SubscribeContent("d0", {});
  sub.mutable_bytes().pop_back();  // variable count, rewritten below
  sub.UByte(2);
  for (const char* k : {"key-number-one", "key-number-two"}) {
    sub.UByte(libsumo::VAR_PARAMETER);
    sub.TypedString(k);
  }
  const Status subscription = RunOne(libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE, sub);
  EXPECT_EQ(subscription.result, libsumo::RTYPE_ERR);
  EXPECT_TRUE(Contains(subscription.description, "take 40 bytes")) << subscription.description;
  EXPECT_TRUE(session_.subscriptions.empty());
}

// Each stored parameter counts key + value + kParameterEntryBytes (64).
TEST_F(CommandLimitsTest, StoredParametersAreCappedAndFreedWhenTheVehicleLeaves) {
  constexpr int kSet = libsumo::CMD_SET_VEHICLE_VARIABLE;
  CommandLimits l = Small();
  l.max_parameter_bytes = 2 * (kParameterEntryBytes + 20);
  CommandProcessor processor(backend_, "test", l);
  auto set = [&](const std::string& id, const std::string& key, const std::string& value) {
    Writer body;
    AppendCommand(body, kSet, SetParameterContent(id, key, value).bytes());
    Writer out;
    processor.ProcessMessage(session_, body.bytes(), &out);
    const std::vector<Status> s = StatusesOf(out.bytes(), {kSet});
    return s.size() == 1 ? s[0] : Status{};
  };
  backend_.Step();  // d1 departs
  EXPECT_EQ(set("d0", "k1", std::string(18, 'a')).result, libsumo::RTYPE_OK);
  EXPECT_EQ(set("d1", "k2", std::string(18, 'b')).result, libsumo::RTYPE_OK);  // at the limit
  const Status full = set("d3", "k3", "");
  EXPECT_EQ(full.result, libsumo::RTYPE_ERR);
  EXPECT_TRUE(Contains(full.description, "would pass 168 bytes")) << full.description;
  EXPECT_EQ(processor.parameters().count("d3"), 0u);
  // Replacing a value counts the new one only.
  EXPECT_EQ(set("d0", "k1", "a").result, libsumo::RTYPE_OK);
  EXPECT_EQ(set("d0", "k1", std::string(18, 'c')).result, libsumo::RTYPE_OK);
  EXPECT_EQ(set("d0", "k1", std::string(19, 'c')).result, libsumo::RTYPE_ERR);
  while (backend_.Vehicle("d1")) backend_.Step();  // d1 arrives: its parameter is freed
  processor.AfterStep();
  EXPECT_EQ(set("d3", "k4", std::string(18, 'd')).result, libsumo::RTYPE_OK);
}

// Subscription results are bounded by max_answer_bytes: results that would pass it are left out
// of the step answer, whose status then says so, and a subscription whose first result would
// pass it is refused.
TEST_F(CommandLimitsTest, SubscriptionResultsPastTheAnswerCapAreLeftOutWithAnError) {
  CommandLimits l = Small();
  l.max_commands_per_message = 100;
  l.max_subscriptions = 10;
  l.max_answer_bytes = 150;
  CommandProcessor processor(backend_, "test", l);  // d0 and d3 fly
  auto context = [](const std::string& ego) {
    Writer w;
    w.Double(libsumo::INVALID_DOUBLE_VALUE);
    w.Double(libsumo::INVALID_DOUBLE_VALUE);
    w.String(ego);
    w.UByte(libsumo::CMD_GET_VEHICLE_VARIABLE);
    w.Double(1e6);  // every drone
    w.UByte(1);
    w.UByte(libsumo::VAR_POSITION3D);
    return w;
  };
  constexpr int kContext = libsumo::CMD_SUBSCRIBE_VEHICLE_CONTEXT;
  constexpr int kSim = libsumo::CMD_SUBSCRIBE_SIM_VARIABLE;
  auto run = [&](int id, const Writer& content) {
    Writer body;
    AppendCommand(body, id, content.bytes());
    Writer out;
    processor.ProcessMessage(session_, body.bytes(), &out);
    const std::vector<Status> s = StatusesOf(out.bytes(), {id});
    return s.size() == 1 ? s[0] : Status{};
  };
  EXPECT_EQ(run(kSim, SubscribeContent("", {libsumo::VAR_TIME})).result, libsumo::RTYPE_OK);
  EXPECT_EQ(run(kContext, context("d0")).result, libsumo::RTYPE_OK);  // 2 drones: 84 bytes
  backend_.Step();
  backend_.Step();  // all five fly: the context result takes 189 bytes
  Writer step;
  AppendCommand(step, libsumo::CMD_SIMSTEP, SimStepContent(0).bytes());
  Writer out;
  ASSERT_EQ(processor.ProcessMessage(session_, step.bytes(), &out).action, Action::kStep);
  backend_.Step();
  processor.ResumeAfterStep(session_, &out);
  Reader r(out.bytes());
  const auto s = ReadStatus(r);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->result, libsumo::RTYPE_ERR);
  EXPECT_EQ(s->description,
            "Subscription results passed 150 bytes, the server's limit; the results from 'd0' "
            "on are left out of this step.");
  EXPECT_EQ(r.Int(), 1);                         // the simulation subscription's result only
  EXPECT_EQ(session_.subscriptions.size(), 2u);  // both kept

  const Status refused = run(kContext, context("d3"));
  EXPECT_EQ(refused.result, libsumo::RTYPE_ERR);
  EXPECT_EQ(refused.description,
            "Subscription refused: its result passes 150 bytes, the server's limit.");
  EXPECT_EQ(session_.subscriptions.size(), 2u);
}

TEST_F(CommandLimitsTest, SubscriptionsPastTheCapGetAnError) {
  constexpr int kVeh = libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE;
  constexpr int kSim = libsumo::CMD_SUBSCRIBE_SIM_VARIABLE;
  EXPECT_EQ(RunOne(kVeh, SubscribeContent("d0", {libsumo::VAR_SPEED})).result, libsumo::RTYPE_OK);
  EXPECT_EQ(RunOne(kVeh, SubscribeContent("d3", {libsumo::VAR_SPEED})).result, libsumo::RTYPE_OK);
  const Status third = RunOne(kSim, SubscribeContent("", {libsumo::VAR_TIME}));
  EXPECT_EQ(third.result, libsumo::RTYPE_ERR);
  EXPECT_EQ(third.description, "Subscription refused: a client may hold at most 2 subscriptions.");
  // Replacing one is not a new one; after an unsubscribe there is room again.
  EXPECT_EQ(RunOne(kVeh, SubscribeContent("d0", {libsumo::VAR_POSITION3D})).result,
            libsumo::RTYPE_OK);
  EXPECT_EQ(RunOne(kVeh, SubscribeContent("d3", {})).result, libsumo::RTYPE_OK);
  EXPECT_EQ(RunOne(kSim, SubscribeContent("", {libsumo::VAR_TIME})).result, libsumo::RTYPE_OK);
  EXPECT_EQ(session_.subscriptions.size(), 2u);
}

}  // namespace
}  // namespace utm::traci
