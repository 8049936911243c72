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

/// Most subscriptions (variable and context together) one client may hold; a further one is
/// refused with an error. Bounds the per-step work of a client: a context subscription costs one
/// neighbour query plus its variables per neighbour.
inline constexpr std::size_t kMaxSubscriptionsPerClient = 256;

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

  /// backend must outlive the processor. version is the getVersion string.
  CommandProcessor(Backend& backend, std::string version);

  /// Executes the commands of one message body (without the int32 total length), appending
  /// status + result commands to *out. Stops at a simulationStep (kStep) or close (kClose).
  /// Malformed commands are answered with RTYPE_ERR, unknown ones with RTYPE_NOTIMPLEMENTED.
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
  /// Appends one subscription response; returns false when the object is gone.
  bool WriteSubscriptionResult(const Subscription& s, Writer* out, std::string* error);
  /// Appends the variables of `s` for object `id` (var, status, value per variable).
  void WriteSubscribedVariables(const Subscription& s, int domain_command, const std::string& id,
                                Writer& content);
  VarStatus WriteVariable(int domain_command, int var, const std::string& id, Reader& arg,
                          Writer& out, std::string* error);

  Backend& backend_;
  std::string version_;
  VehicleParameters parameters_;
};

}  // namespace utm::traci
