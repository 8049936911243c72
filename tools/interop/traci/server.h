// TCP TraCI server: accepts SUMO clients (Python traci, libtraci, ...) and runs the lockstep
// schedule SUMO uses for several clients. Single-threaded poll() loop; non-blocking sockets, so
// a slow, silent or malicious client cannot block the others except where SUMO's lockstep
// semantics require waiting for it (see docs/traci.md).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "tools/interop/traci/backend.h"
#include "tools/interop/traci/command_processor.h"

namespace utm::traci {

/// Server settings. The caps (max_*, the timeouts) bound what one client can make the server do
/// or hold; their defaults are far above what SUMO's clients need (docs/traci.md, "Limits").
/// Going past a cap is answered with an RTYPE_ERR status naming it where SUMO would answer;
/// only the buffer caps and timeouts close a connection.
struct ServerOptions {
  /// IPv4 address to bind; loopback by default. "0.0.0.0" exposes the server to the network.
  std::string bind_address = "127.0.0.1";
  /// TCP port in [0, 65535]; 0 picks a free ephemeral port (see Server::port()).
  int port = 8813;
  /// Clients that must connect before the first step (SUMO's --num-clients), in [1, 64].
  /// With more than one, each sends setOrder first; steps run in that order.
  int num_clients = 1;
  /// A message whose first byte has arrived must be complete within this time [s], in
  /// (0, 86400], else the connection is dropped.
  double message_timeout_s = 5.0;
  /// When > 0: a stepping client the schedule is waiting for that sends nothing for this long
  /// [s] is dropped so the others continue. 0 waits forever, as SUMO does. In [0, 86400].
  double idle_timeout_s = 0.0;
  /// When > 0: a connection outside the lockstep (a late client that has not stepped) that
  /// neither sends nor is sent anything for this long [s] is closed; a late client that joined
  /// the lockstep is dropped when it keeps the others waiting this long in silence (unless
  /// idle_timeout_s, which then applies, is set). 0 = never. In [0, 86400].
  double connection_idle_timeout_s = 300.0;
  /// Largest accepted message [bytes], in [64, 2^30]. A longer one is answered with one
  /// RTYPE_ERR status (with the id of its first command) and its bytes are discarded as they
  /// arrive; a length field < 4 drops the connection (the stream cannot be resynchronised).
  std::size_t max_message_bytes = 4u << 20;
  /// Most bytes buffered from one client that it has sent and the server has not yet run
  /// [bytes], in [max_message_bytes, 2^30]; while it is full the server reads nothing more
  /// from that client (TCP then holds the sender back).
  std::size_t max_receive_buffer_bytes = 4u << 20;
  /// Most answer bytes queued for one client that it has not read [bytes], in [1024, 2^30]; a
  /// client past it is dropped. Also the largest answer to one message (an answer this long
  /// gets RTYPE_ERR for its next command and the rest of that message is skipped).
  std::size_t max_send_buffer_bytes = 16u << 20;
  /// Most commands run from one message, >= 1 (CommandLimits::max_commands_per_message).
  std::size_t max_commands_per_message = CommandLimits{}.max_commands_per_message;
  /// Most subscriptions per client, variable and context together, >= 1.
  std::size_t max_subscriptions_per_client = CommandLimits{}.max_subscriptions;
  /// Longest string in a request [bytes], in [1, max_message_bytes] (CommandLimits).
  std::size_t max_string_bytes = CommandLimits{}.max_string_bytes;
  /// Most items of a list or compound in a request, >= 1.
  std::size_t max_list_items = CommandLimits{}.max_list_items;
  /// Most bytes of generic vehicle parameters stored, all clients and vehicles together, >= 1.
  std::size_t max_parameter_bytes = CommandLimits{}.max_parameter_bytes;
  /// Most simultaneous connections, in [num_clients, 4096]; a further connection is accepted
  /// and closed at once (refused) so its client does not wait in the backlog.
  int max_clients = 64;
  /// Accept connections after the first num_clients (they join the lockstep with their first
  /// simulationStep; until then their commands are served between steps).
  bool accept_late_clients = true;
  /// Return from Run() once every client has left (after num_clients had connected).
  bool exit_when_all_closed = true;
  /// getVersion string.
  std::string version = "UTM TraCI server 0.1 (TraCI 20, SUMO 1.15 compatible)";
};

/// Throws std::invalid_argument naming the first field of `options` out of its range (the
/// ranges documented above; bind_address is checked when binding).
void ValidateServerOptions(const ServerOptions& options);

/// Counters for monitoring and tests (monotonic, readable from any thread).
struct ServerStats {
  std::uint64_t accepted = 0;              ///< connections accepted
  std::uint64_t closed_by_client = 0;      ///< close command or orderly socket shutdown
  std::uint64_t dropped_bad_length = 0;    ///< message length field out of range
  std::uint64_t dropped_timeout = 0;       ///< partial message or idle timeout
  std::uint64_t dropped_socket_error = 0;  ///< reset or other socket error
  std::uint64_t dropped_send_buffer = 0;   ///< unread answers past max_send_buffer_bytes
  std::uint64_t refused_connections = 0;   ///< closed at once: max_clients were connected
  std::uint64_t refused_messages = 0;      ///< longer than max_message_bytes, skipped
  std::uint64_t messages = 0;              ///< messages processed
  std::uint64_t steps = 0;                 ///< Backend::Step() calls
};

class Server {
 public:
  /// Binds and listens immediately (so port() is known before Run()). Throws
  /// std::invalid_argument for bad options (names the value) and std::runtime_error when the
  /// socket cannot be bound.
  Server(Backend& backend, ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  /// The bound TCP port.
  int port() const;
  /// Serves clients until every client has left (see ServerOptions::exit_when_all_closed) or
  /// Stop() is called. Call from one thread only.
  void Run();
  /// Makes Run() return soon; safe from any thread and from signal-free contexts.
  void Stop();
  ServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace utm::traci
