// Decodes TraCI commands of one client and executes them against the Backend: version, step
// requests, setOrder, close, vehicle/simulation getters, vehicle setters (moveToXY, setSpeed and
// the external-control parameter), variable subscriptions and vehicle context subscriptions.
// Networking and the multi-client schedule live in Server; this class only turns message bodies
// into response bodies.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "tools/interop/traci/backend.h"
#include "tools/interop/traci/storage.h"
#include "tools/interop/traci/variables.h"

namespace utm::traci {

/// Bounds on what one client may ask of the processor. Going past one is answered with an
/// RTYPE_ERR status naming the limit; the connection stays usable. The defaults are far above
/// what SUMO's clients send (Server sets these from ServerOptions).
struct CommandLimits {
  /// Most commands run from one message, >= 1; the next command gets RTYPE_ERR and the rest
  /// of the message is skipped.
  std::size_t max_commands_per_message = 65536;
  /// Most subscriptions (variable and context together) one client may hold, >= 1. Bounds the
  /// per-step work of a client: a context subscription costs one neighbour query plus its
  /// variables per neighbour.
  std::size_t max_subscriptions = 256;
  /// Longest string in a request [bytes], >= 1 (ids, parameter keys and values, edge names);
  /// also the most bytes one subscription stores (its object id plus its parameter keys).
  std::size_t max_string_bytes = 4096;
  /// Most items of a list or compound in a request, >= 1.
  std::size_t max_list_items = 1024;
  /// Most bytes of generic vehicle parameters stored (all vehicles), >= 1: each counts its key,
  /// its value and kParameterEntryBytes.
  std::size_t max_parameter_bytes = 16u << 20;
  /// Largest answer to one message [bytes], >= 1: once the answer is this long, the next command
  /// gets RTYPE_ERR and the rest of the message is skipped. Subscription results that would pass
  /// it are left out of a step answer, whose status is then RTYPE_ERR saying so, and a
  /// subscription whose first result would pass it is refused.
  std::size_t max_answer_bytes = 16u << 20;
};

/// What one stored vehicle parameter counts against CommandLimits::max_parameter_bytes besides
/// its key and value [bytes] (the map's bookkeeping), so many empty parameters are bounded too.
inline constexpr std::size_t kParameterEntryBytes = 64;

/// One subscription of a client: variables (vehicle 0xd4, simulation 0xdb) or the context of a
/// vehicle (0x84: the variables of every vehicle within `range` of it, itself included).
struct Subscription {
  /// CMD_SUBSCRIBE_VEHICLE_VARIABLE, CMD_SUBSCRIBE_SIM_VARIABLE or CMD_SUBSCRIBE_VEHICLE_CONTEXT
  int command = 0;
  std::string object_id;  ///< vehicle id (any string, usually "", for the simulation domain)
  /// Context subscriptions: the domain of the neighbours (CMD_GET_VEHICLE_VARIABLE, the only one
  /// supported) and the range [m], >= 0, 3-D distance from the ego vehicle.
  int context_domain = 0;
  double range = 0.0;
  double begin = 0.0;          ///< first time [s] results are sent; INVALID_DOUBLE_VALUE = at once
  double end = 0.0;            ///< last time [s] results are sent; INVALID_DOUBLE_VALUE = forever
  std::vector<int> variables;  ///< variable ids, in request order
  std::vector<std::vector<std::uint8_t>> args;  ///< per variable: raw parameter bytes (or empty)
};

/// Protocol state of one connected client.
struct ClientSession {
  std::vector<Subscription> subscriptions;
  /// The message body being executed, and the offset of the command after the simulationStep
  /// it waits for (run after the step; no copy of the message's tail is made).
  std::vector<std::uint8_t> message;
  std::size_t resume_at = 0;
  std::size_t commands_run = 0;  ///< commands of `message` run so far
  /// Called for setOrder(order); returns false and sets *error to refuse (e.g. order taken).
  /// When empty every order is accepted.
  std::function<bool(int order, std::string* error)> set_order;
};

class CommandProcessor {
 public:
  enum class Action {
    kReply,  ///< send the response body now
    kStep,   ///< a simulationStep is pending: wait until Time() >= target_time, then resume
    kClose,  ///< send the response body, then close the connection
  };
  struct Outcome {
    Action action = Action::kReply;
    double target_time = 0.0;  ///< kStep only: simulation time [s] to reach
  };

  /// backend must outlive the processor. version is the getVersion string. Every limit >= 1.
  CommandProcessor(Backend& backend, std::string version, CommandLimits limits = {});

  /// Executes the commands of one message body (without the int32 total length), appending
  /// status + result commands to *out. Stops at a simulationStep (kStep) or close (kClose).
  /// Malformed commands are answered with RTYPE_ERR, unknown ones with RTYPE_NOTIMPLEMENTED,
  /// and requests over a CommandLimits bound with RTYPE_ERR. The body is moved into the
  /// session (no copy).
  Outcome ProcessMessage(ClientSession& session, std::vector<std::uint8_t>&& body, Writer* out);
  /// As above for a body the caller keeps (copied once into the session).
  Outcome ProcessMessage(ClientSession& session, std::span<const std::uint8_t> body, Writer* out);

  /// After the step the session waited for: appends the simulationStep response (status and
  /// the subscription results) and runs the session's remaining commands.
  Outcome ResumeAfterStep(ClientSession& session, Writer* out);

  /// Housekeeping after every Backend::Step(): forgets parameters of vehicles that left.
  void AfterStep();

  /// Simulation time [s] a simulationStep(requested) aims at: one step for 0, else `requested`
  /// (a time already reached means no step, as in SUMO: see Reached()).
  double StepTarget(double requested) const;
  /// True when the backend's time has reached `target` [s] (within a microsecond).
  bool Reached(double target) const;

  const VehicleParameters& parameters() const { return parameters_; }
  const CommandLimits& limits() const { return limits_; }

 private:
  /// Runs session.message's commands from byte offset `from`.
  Outcome RunCommands(ClientSession& session, std::size_t from, Writer* out);
  void Version(Writer* out);
  void SetOrder(ClientSession& session, std::span<const std::uint8_t> content, Writer* out);
  void GetVariable(int command, std::span<const std::uint8_t> content, Writer* out);
  void SetVehicleVariable(std::span<const std::uint8_t> content, Writer* out);
  void MoveToXY(const std::string& id, Reader& r, Writer* out);
  void Subscribe(ClientSession& session, int command, std::span<const std::uint8_t> content,
                 Writer* out);
  enum class ResultWrite { kWritten, kGone, kTooLarge };
  /// Appends one subscription response unless its object is gone (kGone) or the response would
  /// take more than `budget` bytes (kTooLarge, checked per context object); nothing is
  /// appended then.
  ResultWrite WriteSubscriptionResult(const Subscription& s, Writer* out, std::size_t budget);
  /// Bytes the answer in `out` may still grow by under CommandLimits::max_answer_bytes.
  std::size_t AnswerBudget(const Writer& out) const;
  /// Appends the variables of `s` for object `id` (var, status, value per variable).
  void WriteSubscribedVariables(const Subscription& s, int domain_command, const std::string& id,
                                Writer& content);
  VarStatus WriteVariable(int domain_command, int var, const std::string& id, Reader& arg,
                          Writer& out, std::string* error);
  /// Stores parameter `key` = `value` of vehicle `id` unless the stored total would pass
  /// CommandLimits::max_parameter_bytes (then false).
  bool StoreParameter(const std::string& id, const std::string& key, const std::string& value);

  Backend& backend_;
  std::string version_;
  CommandLimits limits_;
  VehicleParameters parameters_;
  std::size_t parameter_bytes_ = 0;  ///< keys plus values in parameters_
};

}  // namespace utm::traci
