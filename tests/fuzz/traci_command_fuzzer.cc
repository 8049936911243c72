// Fuzz target: the TraCI command processor (tools/interop/traci/command_processor.h) over the
// production backend (SimBackend) of tests/data/scenarios/good/three_agents.pbtxt, driven as
// utm serve drives it for one client.
//
// The input is the client's byte stream: MessageAssembler cuts it into messages, each is
// processed, and a pending simulationStep is served by stepping the backend (at most
// kMaxSteps steps per input; a later target is simply not reached). The answer to a message
// without a simulationStep must be a well-framed sequence of commands (a step's answer carries
// a subscription count between its status and its results, which only a client that knows its
// request can read). The backend and processor are fresh per input, so runs do
// not depend on each other; the World is compiled once.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "policy/controller.h"
#include "policy/scripted_controllers.h"
#include "scenarios/loader.h"
#include "scenarios/world_builder.h"
#include "tests/fuzz/fuzz_check.h"
#include "tools/interop/traci/command_processor.h"
#include "tools/interop/traci/framing.h"
#include "tools/interop/traci/sim_backend.h"
#include "tools/interop/traci/storage.h"
#include "utm/world.h"

namespace {

/// Backend steps one input may cause (the three-agent episode is 600 steps at most).
constexpr int kMaxSteps = 64;
/// Largest message the assembler accepts [bytes] (utm serve's default cap is larger; inputs
/// are kept short by libFuzzer's -max_len anyway).
constexpr std::size_t kMaxMessageBytes = 1 << 20;

const utm::World& world() {
  static const utm::World w = [] {
    const std::string file = UTM_SOURCE_DIR "/tests/data/scenarios/good/three_agents.pbtxt";
    return utm::scenario::buildWorld(utm::scenario::loadScenario(file), file);
  }();
  return w;
}

std::vector<std::unique_ptr<utm::policy::Controller>> controllers(const utm::World& w) {
  std::vector<std::unique_ptr<utm::policy::Controller>> c;
  for (const auto& agent : w.agents) {
    if (agent.role == utm::Role::kAdversary) {
      c.push_back(std::make_unique<utm::policy::PursuitInterceptor>());
    } else {
      c.push_back(std::make_unique<utm::policy::RouteFollower>());
    }
  }
  return c;
}

/// Aborts unless `answer` is a sequence of whole commands.
void requireFramed(const utm::traci::Writer& answer) {
  utm::traci::CommandCursor cursor(std::span<const std::uint8_t>(answer.bytes()));
  utm::traci::CommandView cmd;
  utm::traci::CommandCursor::Result r;
  while ((r = cursor.Next(&cmd)) == utm::traci::CommandCursor::Result::kCommand) {
  }
  utm::fuzz::require(r == utm::traci::CommandCursor::Result::kEnd, "answer is not well framed",
                     "at byte " + std::to_string(cursor.position()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using Action = utm::traci::CommandProcessor::Action;
  utm::traci::SimBackend backend(world(), controllers(world()), 1);
  utm::traci::CommandProcessor processor(backend, "utm fuzz");
  utm::traci::ClientSession session;
  utm::traci::MessageAssembler assembler(kMaxMessageBytes);
  assembler.Feed(std::span<const std::uint8_t>(data, size));
  int steps = 0;
  std::vector<std::uint8_t> body;
  while (true) {
    const auto next = assembler.Next(&body);
    if (next == utm::traci::MessageAssembler::Result::kTooLong) continue;
    if (next != utm::traci::MessageAssembler::Result::kMessage) break;
    utm::traci::Writer out;
    auto outcome = processor.ProcessMessage(session, std::move(body), &out);
    const bool stepped = outcome.action == Action::kStep;
    while (outcome.action == Action::kStep) {
      if (!processor.Reached(outcome.target_time)) {
        if (steps == kMaxSteps) break;
        backend.Step();
        processor.AfterStep();
        ++steps;
        continue;
      }
      outcome = processor.ResumeAfterStep(session, &out);
    }
    if (!stepped) requireFramed(out);
    if (outcome.action != Action::kReply) break;  // close, or a step beyond the budget
  }
  return 0;
}
