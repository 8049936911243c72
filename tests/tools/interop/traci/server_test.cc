#include "tools/interop/traci/server.h"

#include <gtest/gtest.h>
#include <libsumo/TraCIConstants.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>

#include "tests/tools/interop/traci/linear_backend.h"
#include "tests/tools/interop/traci/raw_client.h"

namespace utm::traci {
namespace {

using namespace std::chrono_literals;
using testing::GetVarContent;
using testing::LinearBackend;
using testing::MoveToXYContent;
using testing::OrderContent;
using testing::RawClient;
using testing::ReadStatus;
using testing::SetParameterContent;
using testing::SimStepContent;
using testing::Status;
using testing::StatusesOf;
using testing::SubscribeContent;
using Bytes = std::vector<std::uint8_t>;

/// Server over a LinearBackend, running in a background thread on an ephemeral port.
class Harness {
 public:
  explicit Harness(ServerOptions options = {}, int drones = 5)
      : backend_(drones, 0.1), server_(backend_, WithEphemeralPort(std::move(options))) {
    done_ = std::async(std::launch::async, [this] { server_.Run(); });
  }
  ~Harness() {
    server_.Stop();
    done_.wait();
  }
  int port() const { return server_.port(); }
  Server& server() { return server_; }
  /// True when Run() returned within timeout.
  bool Finished(std::chrono::milliseconds timeout) {
    return done_.wait_for(timeout) == std::future_status::ready;
  }

 private:
  static ServerOptions WithEphemeralPort(ServerOptions o) {
    o.port = 0;
    return o;
  }
  LinearBackend backend_;
  Server server_;
  std::future<void> done_;
};

/// Parses a response holding exactly one status; nullopt when it does not.
std::optional<Status> OnlyStatus(const std::optional<Bytes>& body) {
  if (!body) return std::nullopt;
  Reader r(*body);
  auto s = ReadStatus(r);
  if (!s || !r.at_end()) return std::nullopt;
  return s;
}

/// Reads the simulation time from a get-simulation-variable response.
double TimeOf(RawClient& c) {
  const auto body = c.Call(libsumo::CMD_GET_SIM_VARIABLE, GetVarContent(libsumo::VAR_TIME, ""));
  if (!body) return -1;
  Reader r(*body);
  if (!ReadStatus(r)) return -1;
  r.UByte();
  r.UByte();
  r.UByte();
  r.String();
  const double t = r.TypedDouble();
  return r.ok() ? t : -1;
}

std::optional<Vec3> PositionFrom(const std::optional<Bytes>& body) {
  if (!body) return std::nullopt;
  Reader r(*body);
  const auto s = ReadStatus(r);
  if (!s || s->result != libsumo::RTYPE_OK) return std::nullopt;
  r.UByte();
  r.UByte();
  r.UByte();
  r.String();
  if (r.UByte() != libsumo::POSITION_3D) return std::nullopt;
  Vec3 p;
  p.x() = r.Double();
  p.y() = r.Double();
  p.z() = r.Double();
  if (!r.ok()) return std::nullopt;
  return p;
}

std::optional<Vec3> Position(RawClient& c, const std::string& id) {
  return PositionFrom(
      c.Call(libsumo::CMD_GET_VEHICLE_VARIABLE, GetVarContent(libsumo::VAR_POSITION3D, id)));
}

/// Sends simulationStep(0) and checks the step answer (status OK + subscription count).
bool Step(RawClient& c, std::chrono::milliseconds timeout = 5000ms) {
  Writer body;
  AppendCommand(body, libsumo::CMD_SIMSTEP, SimStepContent(0).bytes());
  if (!c.Send(body)) return false;
  const auto reply = c.Receive(timeout);
  if (!reply) return false;
  Reader r(*reply);
  const auto s = ReadStatus(r);
  return s && s->id == libsumo::CMD_SIMSTEP && s->result == libsumo::RTYPE_OK && r.Int() >= 0;
}

bool SendStep(RawClient& c) {
  Writer body;
  AppendCommand(body, libsumo::CMD_SIMSTEP, SimStepContent(0).bytes());
  return c.Send(body);
}

/// The lockstep client the hostile ones must not block: steps in a thread (2 s per answer at
/// most) until stopped, checking that each step advances the time by 0.1 s.
class GoodStepper {
 public:
  /// Connect it first, so it is the lockstep participant (num_clients = 1).
  explicit GoodStepper(int port) : client_(port), thread_([this] { Loop(); }) {}
  ~GoodStepper() { Stop(); }
  GoodStepper(const GoodStepper&) = delete;
  GoodStepper& operator=(const GoodStepper&) = delete;

  /// Stops stepping; true when every step was answered in time with the expected time.
  bool Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return ok_;
  }
  /// Waits until `n` more steps were made (false when stepping failed or took over 10 s).
  bool MoreSteps(int n) {
    const int target = steps_ + n;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (ok_ && steps_ < target && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(1ms);
    }
    return ok_ && steps_ >= target;
  }
  int steps() const { return steps_; }

 private:
  void Loop() {
    while (!stop_) {
      if (!Step(client_, 2000ms) || std::abs(TimeOf(client_) - 0.1 * (steps_ + 1)) > 1e-9) {
        ok_ = false;
        return;
      }
      ++steps_;
      std::this_thread::sleep_for(1ms);
    }
  }

  RawClient client_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> ok_{true};
  std::atomic<int> steps_{0};
  std::thread thread_;
};

/// One message of `count` simulationStep(-1) commands (a time already reached: each is
/// answered without stepping), 11 bytes per command.
Writer PastSteps(int count) {
  Writer one;
  AppendCommand(one, libsumo::CMD_SIMSTEP, SimStepContent(-1.0).bytes());
  Writer body;
  body.mutable_bytes().reserve(one.size() * static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) body.Raw(one.bytes());
  return body;
}

TEST(ServerTest, RejectsBadOptions) {
  LinearBackend backend(1, 0.1);
  ServerOptions o;
  o.port = 70000;
  EXPECT_THROW(Server(backend, o), std::invalid_argument);
  o.port = 0;
  o.bind_address = "not-an-address";
  EXPECT_THROW(Server(backend, o), std::invalid_argument);
  o.bind_address = "127.0.0.1";
  o.num_clients = 0;
  EXPECT_THROW(Server(backend, o), std::invalid_argument);
  o.num_clients = 1;
  o.message_timeout_s = 0;
  EXPECT_THROW(Server(backend, o), std::invalid_argument);
  o.message_timeout_s = 5;
  for (const double t : {-1.0, 1e300, std::numeric_limits<double>::quiet_NaN()}) {
    o.idle_timeout_s = t;
    EXPECT_THROW(Server(backend, o), std::invalid_argument) << t;
    o.idle_timeout_s = 0;
    o.connection_idle_timeout_s = t;
    EXPECT_THROW(Server(backend, o), std::invalid_argument) << t;
    o.connection_idle_timeout_s = 0;
  }
  o.max_receive_buffer_bytes = o.max_message_bytes - 1;  // could never hold a whole message
  EXPECT_THROW(Server(backend, o), std::invalid_argument);
  o.max_receive_buffer_bytes = o.max_message_bytes;
  o.max_send_buffer_bytes = 10;
  EXPECT_THROW(Server(backend, o), std::invalid_argument);
  o.max_send_buffer_bytes = 1 << 20;
  o.max_commands_per_message = 0;
  EXPECT_THROW(Server(backend, o), std::invalid_argument);
  o.max_commands_per_message = 1;
  o.max_clients = 0;
  EXPECT_THROW(Server(backend, o), std::invalid_argument);
  o.max_clients = 1;
  EXPECT_NO_THROW(Server(backend, o));
}

TEST(ServerTest, PortInUseIsARuntimeError) {
  Harness h;
  LinearBackend backend(1, 0.1);
  ServerOptions o;
  o.port = h.port();
  EXPECT_THROW(Server(backend, o), std::runtime_error);
}

TEST(ServerTest, SingleClientSessionAndCleanClose) {
  Harness h;
  RawClient c(h.port());
  const auto version = c.Call(libsumo::CMD_GETVERSION, Writer());
  ASSERT_TRUE(version);
  Reader r(*version);
  ASSERT_EQ(ReadStatus(r)->result, libsumo::RTYPE_OK);
  r.UByte();
  r.UByte();
  EXPECT_EQ(r.Int(), libsumo::TRACI_VERSION);
  EXPECT_EQ(TimeOf(c), 0.0);
  ASSERT_TRUE(Step(c));
  ASSERT_TRUE(Step(c));
  EXPECT_NEAR(TimeOf(c), 0.2, 1e-12);
  const auto closed = OnlyStatus(c.Call(libsumo::CMD_CLOSE, Writer()));
  ASSERT_TRUE(closed);
  EXPECT_EQ(closed->result, libsumo::RTYPE_OK);
  EXPECT_TRUE(c.WaitClosed(2000ms));
  EXPECT_TRUE(h.Finished(2000ms));  // the last client left
  EXPECT_EQ(h.server().stats().steps, 2u);
}

TEST(ServerTest, StepToTimeAdvancesSeveralSteps) {
  Harness h;
  RawClient c(h.port());
  Writer body;
  AppendCommand(body, libsumo::CMD_SIMSTEP, SimStepContent(1.0).bytes());
  ASSERT_TRUE(c.Send(body));
  ASSERT_TRUE(c.Receive());
  EXPECT_NEAR(TimeOf(c), 1.0, 1e-9);
  EXPECT_EQ(h.server().stats().steps, 10u);
  // A time already reached is answered without a step (SUMO 1.15 does the same).
  Writer past;
  AppendCommand(past, libsumo::CMD_SIMSTEP, SimStepContent(0.5).bytes());
  ASSERT_TRUE(c.Send(past));
  ASSERT_TRUE(c.Receive());
  EXPECT_NEAR(TimeOf(c), 1.0, 1e-9);
  EXPECT_EQ(h.server().stats().steps, 10u);
  // Step until time >= target: 1.25 -> 1.3.
  Writer ahead;
  AppendCommand(ahead, libsumo::CMD_SIMSTEP, SimStepContent(1.25).bytes());
  ASSERT_TRUE(c.Send(ahead));
  ASSERT_TRUE(c.Receive());
  EXPECT_NEAR(TimeOf(c), 1.3, 1e-9);
}

TEST(ServerTest, TwoClientsLockstepInSetOrder) {
  ServerOptions o;
  o.num_clients = 2;
  Harness h(o);
  RawClient a(h.port());
  RawClient b(h.port());
  EXPECT_EQ(OnlyStatus(a.Call(libsumo::CMD_SETORDER, OrderContent(2)))->result, libsumo::RTYPE_OK);
  EXPECT_EQ(OnlyStatus(b.Call(libsumo::CMD_SETORDER, OrderContent(1)))->result, libsumo::RTYPE_OK);
  // b (order 1) is served first now; a's commands wait until b steps.
  const auto taken = OnlyStatus(b.Call(libsumo::CMD_SETORDER, OrderContent(2)));
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->result, libsumo::RTYPE_ERR);  // taken by a

  // A step needs both clients.
  ASSERT_TRUE(SendStep(a));
  EXPECT_FALSE(a.Receive(300ms));
  ASSERT_TRUE(Step(b));
  ASSERT_TRUE(a.Receive());
  EXPECT_NEAR(TimeOf(b), 0.1, 1e-12);  // b's turn first: a's commands would wait for b

  // Order: b (1) runs its commands before a (2) within a step.
  Writer get;
  AppendCommand(get, libsumo::CMD_GET_VEHICLE_VARIABLE,
                GetVarContent(libsumo::VAR_POSITION3D, "d0").bytes());
  ASSERT_TRUE(a.Send(get));
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(
      OnlyStatus(b.Call(libsumo::CMD_SET_VEHICLE_VARIABLE, MoveToXYContent("d0", 7, 8)))->result,
      libsumo::RTYPE_OK);
  ASSERT_TRUE(SendStep(b));
  const auto p = PositionFrom(a.Receive());
  ASSERT_TRUE(p);
  EXPECT_EQ(p->x(), 7.0);
  EXPECT_EQ(p->y(), 8.0);
  ASSERT_TRUE(Step(a));
  ASSERT_TRUE(b.Receive());
  EXPECT_NEAR(TimeOf(b), 0.2, 1e-12);
}

enum class Vanish { kClose, kReset, kPartialMessage, kSilent, kAfterStep };

class VanishTest : public ::testing::TestWithParam<Vanish> {};

TEST_P(VanishTest, OtherClientKeepsStepping) {
  ServerOptions o;
  o.num_clients = 2;
  o.message_timeout_s = 0.3;
  o.idle_timeout_s = GetParam() == Vanish::kSilent ? 0.3 : 0.0;
  Harness h(o);
  RawClient a(h.port());
  auto b = std::make_unique<RawClient>(h.port());
  ASSERT_EQ(OnlyStatus(a.Call(libsumo::CMD_SETORDER, OrderContent(1)))->result, 0);
  ASSERT_EQ(OnlyStatus(b->Call(libsumo::CMD_SETORDER, OrderContent(2)))->result, 0);
  ASSERT_TRUE(SendStep(a));
  switch (GetParam()) {
    case Vanish::kClose:
      b->Close();
      break;
    case Vanish::kReset:
      b->Abort();
      break;
    case Vanish::kPartialMessage: {
      const Bytes partial{0, 0, 0, 20, 10, libsumo::CMD_SIMSTEP};
      ASSERT_TRUE(b->SendRaw(partial));  // then silence, connection open
      break;
    }
    case Vanish::kSilent:
      break;  // connected, never answers
    case Vanish::kAfterStep:
      ASSERT_TRUE(SendStep(*b));
      b->Close();  // before reading the answer
      break;
  }
  const auto start = std::chrono::steady_clock::now();
  ASSERT_TRUE(a.Receive(3000ms));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 2000ms);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(Step(a, 1000ms));
  EXPECT_NEAR(TimeOf(a), 0.6, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Server, VanishTest,
                         ::testing::Values(Vanish::kClose, Vanish::kReset, Vanish::kPartialMessage,
                                           Vanish::kSilent, Vanish::kAfterStep));

TEST(ServerTest, LateClientIsServedWithoutJoiningTheLockstep) {
  Harness h;
  RawClient g(h.port());
  ASSERT_TRUE(Step(g));
  RawClient late(h.port());
  EXPECT_NEAR(TimeOf(late), 0.1, 1e-12);
  ASSERT_TRUE(Step(g, 1000ms));  // does not wait for `late`
  EXPECT_NEAR(TimeOf(late), 0.2, 1e-12);
  ASSERT_TRUE(SendStep(late));  // joins: now both must step
  ASSERT_TRUE(SendStep(g));
  EXPECT_TRUE(late.Receive());
  EXPECT_TRUE(g.Receive());
  EXPECT_NEAR(TimeOf(g), 0.3, 1e-12);
}

/// Builds malformed input. Well-framed kinds expect a status answer on the same connection;
/// the others break the stream and are sent on a connection that is closed afterwards.
class Garbage {
 public:
  explicit Garbage(std::uint32_t seed) : rng_(seed) {}

  enum class Kind {
    kUnknownCommand,    // framed, unknown id -> RTYPE_NOTIMPLEMENTED
    kBadContent,        // framed known command with truncated / mistyped content -> RTYPE_ERR
    kBadCommandLength,  // framed message, inconsistent command length -> RTYPE_ERR
    kTruncatedTail,     // good command followed by a truncated one -> OK then RTYPE_ERR
    kRandomBytes,       // unframed noise, then close
    kBadMessageLength,  // length field < 4: server drops the connection
    kTruncatedMessage,  // message shorter than its length field, then close
    kTooLongMessage,    // length field > max: error status for its first command, then close
  };
  static constexpr int kKinds = 8;

  Kind NextKind() { return static_cast<Kind>(Uniform(0, kKinds - 1)); }

  Bytes UnknownCommand(int* id) {
    static const std::set<int> known{0x00, 0x02, 0x03, 0x7f, 0xa4, 0xab, 0xc4, 0xd4, 0xdb};
    do {
      *id = Uniform(0, 255);
    } while (known.count(*id) != 0);
    Writer body;
    AppendCommand(body, *id, Random(Uniform(0, 300)));
    return FrameMessage(body.bytes());
  }

  Bytes BadContent(int* id) {
    Writer content;
    switch (Uniform(0, 6)) {
      case 0:  // simulationStep with the wrong payload size
        *id = libsumo::CMD_SIMSTEP;
        content.Raw(Random(Uniform(0, 7)));
        break;
      case 1:  // string length beyond the command
        *id = libsumo::CMD_GET_VEHICLE_VARIABLE;
        content.UByte(libsumo::VAR_POSITION3D);
        content.Int(Uniform(5, 100000));
        content.Raw(Random(Uniform(0, 4)));
        break;
      case 2:  // negative string length
        *id = libsumo::CMD_GET_SIM_VARIABLE;
        content.UByte(libsumo::VAR_TIME);
        content.Int(-Uniform(1, 1000));
        break;
      case 3:  // moveToXY with a wrong compound
        *id = libsumo::CMD_SET_VEHICLE_VARIABLE;
        content.UByte(libsumo::MOVE_TO_XY);
        content.String("d0");
        content.UByte(libsumo::TYPE_COMPOUND);
        content.Int(Uniform(0, 1) == 0 ? Uniform(9, 1000) : 6);
        content.TypedDouble(1.0);  // edge must be a string
        break;
      case 4:  // truncated subscription
        *id = libsumo::CMD_SUBSCRIBE_VEHICLE_VARIABLE;
        content.Double(0);
        content.Double(10);
        content.String("d0");
        content.UByte(Uniform(2, 50));
        content.UByte(libsumo::VAR_SPEED);
        break;
      case 5:  // setOrder without its int
        *id = libsumo::CMD_SETORDER;
        content.Raw(Random(Uniform(0, 3)));
        break;
      default:  // setParameter with the wrong item count
        *id = libsumo::CMD_SET_VEHICLE_VARIABLE;
        content.UByte(libsumo::VAR_PARAMETER);
        content.String("d0");
        content.UByte(libsumo::TYPE_COMPOUND);
        content.Int(3);
        content.TypedString("utm.external");
        break;
    }
    Writer body;
    AppendCommand(body, *id, content.bytes());
    return FrameMessage(body.bytes());
  }

  Bytes BadCommandLength(int* id) {
    Writer body;
    *id = Uniform(0, 255);
    switch (Uniform(0, 2)) {
      case 0:
        body.UByte(1);  // shorter than its own header
        body.UByte(*id);
        break;
      case 1:
        body.UByte(Uniform(10, 255));  // longer than the message
        body.UByte(*id);
        body.Raw(Random(Uniform(0, 7)));
        break;
      default:
        body.UByte(0);  // long form with a bad length
        body.Int(Uniform(0, 1) == 0 ? Uniform(0, 5) : Uniform(1000, 1 << 30));
        body.UByte(*id);
        break;
    }
    return FrameMessage(body.bytes());
  }

  Bytes TruncatedTail() {
    Writer body;
    AppendCommand(body, libsumo::CMD_GET_SIM_VARIABLE,
                  GetVarContent(libsumo::VAR_TIME, "").bytes());
    body.UByte(30);
    body.UByte(libsumo::CMD_GET_VEHICLE_VARIABLE);
    body.Raw(Random(Uniform(0, 20)));
    return FrameMessage(body.bytes());
  }

  Bytes RandomBytes() { return Random(Uniform(1, 200)); }

  Bytes BadMessageLength() {
    Writer w;
    w.Int(Uniform(0, 1) == 0 ? Uniform(0, 3) : -Uniform(1, 1 << 30));
    w.Raw(Random(Uniform(0, 50)));
    return std::move(w.mutable_bytes());
  }

  /// The head of a message longer than 1 MiB (its first command's id is *id).
  Bytes TooLongMessage(int* id) {
    Writer w;
    w.Int(Uniform(2 << 20, 1 << 30));
    *id = Uniform(0, 255);
    AppendCommand(w, *id, Random(Uniform(4, 300)));
    return std::move(w.mutable_bytes());
  }

  Bytes TruncatedMessage() {
    Writer body;
    AppendCommand(body, libsumo::CMD_GET_VEHICLE_VARIABLE,
                  GetVarContent(libsumo::VAR_POSITION3D, "d0").bytes());
    Bytes framed = FrameMessage(body.bytes());
    framed.resize(static_cast<std::size_t>(Uniform(1, static_cast<int>(framed.size()) - 1)));
    return framed;
  }

 private:
  int Uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  Bytes Random(int n) {
    Bytes b(static_cast<std::size_t>(n));
    for (auto& x : b) x = static_cast<std::uint8_t>(Uniform(0, 255));
    return b;
  }
  std::mt19937 rng_;
};

// One message of 1.5 million simulationStep(-1) commands (16.5 MB) with max_message_bytes
// raised to take it: the first max_commands_per_message (65,536, the default) are answered in
// order, the next one gets an error status and the rest are skipped; the server goes on serving
// both clients. Answering used to recurse once per command and copy the message's tail each
// time.
TEST(ServerRobustnessTest, OneAndAHalfMillionPastStepsAreAnsweredUpToTheCommandCap) {
  ServerOptions o;
  o.max_message_bytes = o.max_receive_buffer_bytes = 17u << 20;
  Harness h(o);
  RawClient good(h.port());
  ASSERT_TRUE(Step(good));
  RawClient c(h.port());
  constexpr int kCommands = 1'500'000;
  const Writer body = PastSteps(kCommands);
  ASSERT_LT(body.size(), o.max_message_bytes);
  ASSERT_TRUE(c.Send(body));
  const auto reply = c.Receive(60000ms);
  ASSERT_TRUE(reply);
  Reader r(*reply);
  const auto cap = static_cast<int>(o.max_commands_per_message);
  for (int answered = 0; answered < cap; ++answered) {
    const auto s = ReadStatus(r);
    ASSERT_TRUE(s && s->id == libsumo::CMD_SIMSTEP && s->result == libsumo::RTYPE_OK)
        << "answer " << answered;
    ASSERT_EQ(r.Int(), 0);  // no subscriptions
  }
  const auto refused = ReadStatus(r);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->id, libsumo::CMD_SIMSTEP);
  EXPECT_EQ(refused->result, libsumo::RTYPE_ERR);
  EXPECT_EQ(refused->description,
            "The message holds more than 65536 commands, the server's limit; the rest of it is "
            "skipped.");
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(h.server().stats().steps, 1u);
  // Both step together (c joined the lockstep with its first step command), then c leaves.
  ASSERT_TRUE(SendStep(c));
  ASSERT_TRUE(Step(good));
  ASSERT_TRUE(c.Receive());
  c.Close();
  ASSERT_TRUE(Step(good));
  EXPECT_NEAR(TimeOf(good), 0.3, 1e-12);
}

// With the default options the same message is over max_message_bytes (4 MiB): it is refused
// with one error status as soon as its head has arrived, its bytes are discarded as they come
// and the connection goes on.
TEST(ServerRobustnessTest, AMessageOverTheSizeCapIsRefusedAndTheClientGoesOn) {
  const ServerOptions o;
  Harness h(o);
  RawClient c(h.port());
  const Writer body = PastSteps(1'500'000);
  ASSERT_TRUE(c.Send(body));
  const auto s = OnlyStatus(c.Receive());
  ASSERT_TRUE(s);
  EXPECT_EQ(s->id, libsumo::CMD_SIMSTEP);
  EXPECT_EQ(s->result, libsumo::RTYPE_ERR);
  EXPECT_EQ(s->description, "The message of " + std::to_string(body.size() + 4) +
                                " bytes is over the server's limit of 4194304 bytes; it is "
                                "skipped.");
  ASSERT_TRUE(Step(c));
  EXPECT_NEAR(TimeOf(c), 0.1, 1e-12);
  EXPECT_EQ(h.server().stats().refused_messages, 1u);
  EXPECT_EQ(h.server().stats().steps, 1u);
}

// 256 idle connections: beyond max_clients they are refused at once, the others are closed by
// the idle timeout; the lockstep client steps all the while.
TEST(ServerRobustnessTest, IdleClientsAreRefusedOrTimedOutWhileAGoodClientSteps) {
  ServerOptions o;
  o.max_clients = 16;
  o.connection_idle_timeout_s = 0.2;
  Harness h(o);
  GoodStepper good(h.port());
  ASSERT_TRUE(good.MoreSteps(1));
  std::vector<std::unique_ptr<RawClient>> idle;
  idle.reserve(256);
  for (int i = 0; i < 256; ++i) idle.push_back(std::make_unique<RawClient>(h.port()));
  for (auto& c : idle) EXPECT_TRUE(c->WaitClosed(3000ms));
  EXPECT_TRUE(good.MoreSteps(5));
  EXPECT_TRUE(good.Stop());
  const ServerStats st = h.server().stats();
  EXPECT_GE(st.refused_connections, 1u);
  EXPECT_GE(st.dropped_timeout, 1u);
  EXPECT_EQ(st.refused_connections + st.dropped_timeout, 256u);
}

// A late client (SUMO would refuse it) that joins the lockstep with one step and falls silent
// is dropped after the connection idle timeout, even with idle_timeout_s off (the SUMO default
// for the first num_clients); the good client then steps on.
TEST(ServerRobustnessTest, ALateClientThatJoinsTheLockstepAndFallsSilentIsDropped) {
  ServerOptions o;
  o.connection_idle_timeout_s = 0.2;
  Harness h(o);
  GoodStepper good(h.port());
  ASSERT_TRUE(good.MoreSteps(1));
  RawClient late(h.port());
  ASSERT_TRUE(Step(late));  // joins; from now on every step waits for it
  EXPECT_TRUE(late.WaitClosed(3000ms));
  EXPECT_TRUE(good.MoreSteps(5));
  EXPECT_TRUE(good.Stop());
  EXPECT_EQ(h.server().stats().dropped_timeout, 1u);
}

// One client floods subscriptions (one per message, then 10,000 in one message, variable and
// context): past max_subscriptions_per_client each gets an error status, the good client steps.
TEST(ServerRobustnessTest, SubscriptionFloodGetsErrorStatusesPastTheCap) {
  ServerOptions o;
  o.max_subscriptions_per_client = 8;
  Harness h(o);
  GoodStepper good(h.port());
  RawClient flood(h.port());
  constexpr int kSim = libsumo::CMD_SUBSCRIBE_SIM_VARIABLE;
  constexpr int kContext = libsumo::CMD_SUBSCRIBE_VEHICLE_CONTEXT;
  int ok = 0;
  int refused = 0;
  auto count = [&](const std::vector<Status>& statuses) {
    for (const Status& s : statuses) {
      if (s.result == libsumo::RTYPE_OK) {
        ++ok;
      } else if (s.description ==
                 "Subscription refused: a client may hold at most 8 subscriptions.") {
        ++refused;
      }
    }
  };
  for (int i = 0; i < 100; ++i) {
    const auto answer =
        flood.Call(kSim, SubscribeContent("f" + std::to_string(i), {libsumo::VAR_TIME}));
    ASSERT_TRUE(answer);
    count(StatusesOf(*answer, {kSim}));
  }
  Writer body;
  for (int i = 0; i < 10'000; ++i) {
    if (i % 2 == 0) {
      AppendCommand(body, kSim,
                    SubscribeContent("g" + std::to_string(i), {libsumo::VAR_TIME}).bytes());
    } else {
      Writer context;
      context.Double(libsumo::INVALID_DOUBLE_VALUE);
      context.Double(libsumo::INVALID_DOUBLE_VALUE);
      context.String("d0");
      context.UByte(libsumo::CMD_GET_VEHICLE_VARIABLE);
      context.Double(100.0);
      context.UByte(1);
      context.UByte(libsumo::VAR_POSITION3D);
      AppendCommand(body, kContext, context.bytes());
    }
  }
  ASSERT_TRUE(flood.Send(body));
  const auto answer = flood.Receive();
  ASSERT_TRUE(answer);
  count(StatusesOf(*answer, {kSim, kContext}));
  EXPECT_EQ(ok, 8);
  EXPECT_EQ(refused, 92 + 10'000);
  EXPECT_TRUE(good.MoreSteps(3));
  EXPECT_TRUE(good.Stop());
}

// Strings and lists over their caps get an error status naming the cap; the connection stays.
TEST(ServerRobustnessTest, OversizeStringsAndListsAreAnsweredWithAnErrorStatus) {
  ServerOptions o;
  o.max_string_bytes = 64;
  o.max_list_items = 16;
  Harness h(o);
  RawClient c(h.port());
  ASSERT_TRUE(Step(c));
  auto status = [&](int id, const Writer& content) {
    return OnlyStatus(c.Call(id, content)).value_or(Status{});
  };
  const Status id = status(libsumo::CMD_GET_VEHICLE_VARIABLE,
                           GetVarContent(libsumo::VAR_POSITION3D, std::string(1 << 20, 'd')));
  EXPECT_EQ(id.result, libsumo::RTYPE_ERR);
  EXPECT_EQ(id.description,
            "Get Vehicle Variable: a string of 1048576 bytes is over the server's limit of 64 "
            "bytes.");
  const Status value = status(libsumo::CMD_SET_VEHICLE_VARIABLE,
                              SetParameterContent("d0", "note", std::string(65, 'v')));
  EXPECT_EQ(value.result, libsumo::RTYPE_ERR);
  EXPECT_EQ(value.description,
            "setParameter: a string of 65 bytes is over the server's limit of 64 bytes.");
  Writer list;
  list.UByte(libsumo::MOVE_TO_XY);
  list.String("d0");
  list.UByte(libsumo::TYPE_COMPOUND);
  list.Int(1 << 30);
  const Status compound = status(libsumo::CMD_SET_VEHICLE_VARIABLE, list);
  EXPECT_EQ(compound.result, libsumo::RTYPE_ERR);
  EXPECT_EQ(compound.description,
            "moveToXY: a compound of 1073741824 items is over the server's limit of 16 items.");
  EXPECT_EQ(status(libsumo::CMD_SET_VEHICLE_VARIABLE,
                   SetParameterContent("d0", "note", std::string(64, 'v')))
                .result,
            libsumo::RTYPE_OK);
  ASSERT_TRUE(Step(c));
  EXPECT_NEAR(TimeOf(c), 0.2, 1e-12);
}

// A client that sends requests and never reads the answers: once its unread answers pass
// max_send_buffer_bytes it is dropped; the lockstep client steps all the while.
TEST(ServerRobustnessTest, AClientThatNeverReadsIsDroppedPastItsSendBuffer) {
  ServerOptions o;
  o.max_send_buffer_bytes = 64u << 10;
  Harness h(o, 200);  // 200 drones: an id list answer is about 1.7 kB
  GoodStepper good(h.port());
  ASSERT_TRUE(good.MoreSteps(3));  // all 200 drones have departed
  RawClient sink(h.port(), 4096);
  Writer body;
  for (int i = 0; i < 30; ++i) {
    AppendCommand(body, libsumo::CMD_GET_VEHICLE_VARIABLE,
                  GetVarContent(libsumo::TRACI_ID_LIST, "").bytes());
  }
  // Send until the server drops it (a send then fails) or reports the drop; requests that
  // were buffered before the drop do not count.
  int sent = 0;
  while (h.server().stats().dropped_send_buffer == 0 && sent < 100'000 && sink.Send(body)) ++sent;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (h.server().stats().dropped_send_buffer == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(h.server().stats().dropped_send_buffer, 1u);
  EXPECT_TRUE(sink.WaitClosed(5000ms));
  EXPECT_TRUE(good.MoreSteps(3));
  EXPECT_TRUE(good.Stop());
  std::printf("never-reading client: %d messages of 30 id-list requests sent before its drop\n",
              sent);
}

TEST(ServerRobustnessTest, SurvivesThousandMalformedMessagesWhileServingAGoodClient) {
  ServerOptions o;
  o.message_timeout_s = 0.3;
  o.max_message_bytes = 1 << 20;
  Harness h(o, 3);
  RawClient good(h.port());  // the lockstep participant

  // Clients that start a message and fall silent: the read timeout must drop them.
  std::vector<std::unique_ptr<RawClient>> silent;
  for (int i = 0; i < 5; ++i) {
    silent.push_back(std::make_unique<RawClient>(h.port()));
    ASSERT_TRUE(silent.back()->SendRaw(Bytes{0, 0, 0, 50, 10}));
  }

  std::atomic<bool> bad_done{false};
  std::atomic<int> good_steps{0};
  std::atomic<long long> worst_ms{0};
  std::atomic<bool> good_ok{true};
  std::thread good_thread([&] {
    const Vec3 p0 = LinearBackend::StartOf(0);
    const Vec3 v = LinearBackend::VelocityOf(0);
    int after = 0;
    while (after < 20 && good_ok) {
      const auto t0 = std::chrono::steady_clock::now();
      if (!Step(good, 5000ms)) {
        good_ok = false;
        break;
      }
      const int k = ++good_steps;
      const auto p = Position(good, "d0");
      if (!p || (*p - (p0 + v * (k * 0.1 - 0.1))).norm() > 1e-9) good_ok = false;
      const long long ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                               std::chrono::steady_clock::now() - t0)
                               .count();
      if (ms > worst_ms) worst_ms = ms;
      if (bad_done) ++after;
    }
  });

  Garbage g(20261212);
  std::unique_ptr<RawClient> bad;
  int answered = 0;
  int dropped = 0;
  int too_long = 0;
  int reconnects = 0;
  for (int i = 0; i < 1000; ++i) {
    if (!bad || i % 97 == 0) {
      bad = std::make_unique<RawClient>(h.port());
      ++reconnects;
    }
    int id = 0;
    switch (g.NextKind()) {
      case Garbage::Kind::kUnknownCommand: {
        ASSERT_TRUE(bad->SendRaw(g.UnknownCommand(&id)));
        const auto s = OnlyStatus(bad->Receive(2000ms));
        ASSERT_TRUE(s) << "message " << i;
        EXPECT_EQ(s->id, id);
        EXPECT_EQ(s->result, libsumo::RTYPE_NOTIMPLEMENTED);
        ++answered;
        break;
      }
      case Garbage::Kind::kBadContent: {
        ASSERT_TRUE(bad->SendRaw(g.BadContent(&id)));
        const auto s = OnlyStatus(bad->Receive(2000ms));
        ASSERT_TRUE(s) << "message " << i;
        EXPECT_EQ(s->id, id);
        EXPECT_EQ(s->result, libsumo::RTYPE_ERR) << "message " << i << " id " << id;
        ++answered;
        break;
      }
      case Garbage::Kind::kBadCommandLength: {
        ASSERT_TRUE(bad->SendRaw(g.BadCommandLength(&id)));
        const auto s = OnlyStatus(bad->Receive(2000ms));
        ASSERT_TRUE(s) << "message " << i;
        EXPECT_EQ(s->result, libsumo::RTYPE_ERR);
        ++answered;
        break;
      }
      case Garbage::Kind::kTruncatedTail: {
        ASSERT_TRUE(bad->SendRaw(g.TruncatedTail()));
        const auto body = bad->Receive(2000ms);
        ASSERT_TRUE(body) << "message " << i;
        Reader r(*body);
        EXPECT_EQ(ReadStatus(r)->result, libsumo::RTYPE_OK);
        r.UByte();
        r.UByte();
        r.UByte();
        r.String();
        r.TypedDouble();
        const auto s = ReadStatus(r);
        ASSERT_TRUE(s);
        EXPECT_EQ(s->result, libsumo::RTYPE_ERR);
        EXPECT_TRUE(r.at_end());
        ++answered;
        break;
      }
      case Garbage::Kind::kRandomBytes:
        bad->SendRaw(g.RandomBytes());
        bad.reset();
        break;
      case Garbage::Kind::kBadMessageLength:
        ASSERT_TRUE(bad->SendRaw(g.BadMessageLength()));
        EXPECT_TRUE(bad->WaitClosed(2000ms)) << "message " << i;
        bad.reset();
        ++dropped;
        break;
      case Garbage::Kind::kTruncatedMessage:
        ASSERT_TRUE(bad->SendRaw(g.TruncatedMessage()));
        bad.reset();
        break;
      case Garbage::Kind::kTooLongMessage: {
        ASSERT_TRUE(bad->SendRaw(g.TooLongMessage(&id)));
        const auto s = OnlyStatus(bad->Receive(2000ms));
        ASSERT_TRUE(s) << "message " << i;
        EXPECT_EQ(s->id, id);
        EXPECT_EQ(s->result, libsumo::RTYPE_ERR);
        bad.reset();  // rather than sending the rest
        ++answered;
        ++too_long;
        break;
      }
    }
  }
  // The last reused connection still works normally.
  if (!bad) bad = std::make_unique<RawClient>(h.port());
  EXPECT_GT(TimeOf(*bad), 0.0);
  bad_done = true;
  good_thread.join();
  EXPECT_TRUE(good_ok);
  EXPECT_GE(good_steps, 20);
  EXPECT_LT(worst_ms, 1000) << "a good round trip was stalled";
  for (auto& s : silent) EXPECT_TRUE(s->WaitClosed(2000ms));
  const ServerStats stats = h.server().stats();
  EXPECT_GE(stats.dropped_timeout, 5u);
  EXPECT_GE(stats.dropped_bad_length, static_cast<std::uint64_t>(dropped));  // noise may add
  EXPECT_GE(stats.refused_messages, static_cast<std::uint64_t>(too_long));
  EXPECT_GT(answered, 500);
  EXPECT_GT(reconnects, 100);
  std::printf(
      "robustness: %d answered, %d dropped for bad length, %d connections, %d good "
      "steps, worst good round trip %lld ms\n",
      answered, dropped, reconnects, good_steps.load(), worst_ms.load());
}

}  // namespace
}  // namespace utm::traci
