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

namespace utm::traci {

struct ServerOptions {
  /// IPv4 address to bind; loopback by default. "0.0.0.0" exposes the server to the network.
  std::string bind_address = "127.0.0.1";
  /// TCP port in [0, 65535]; 0 picks a free ephemeral port (see Server::port()).
  int port = 8813;
  /// Clients that must connect before the first step (SUMO's --num-clients), in [1, 64].
  /// With more than one, each sends setOrder first; steps run in that order.
  int num_clients = 1;
  /// A message whose first byte has arrived must be complete within this time [s], > 0,
  /// else the connection is dropped.
  double message_timeout_s = 5.0;
  /// When > 0: a stepping client the schedule is waiting for that sends nothing for this long
  /// [s] is dropped so the others continue. 0 waits forever, as SUMO does.
  double idle_timeout_s = 0.0;
  /// Largest accepted message [bytes], >= 64; a longer length field drops the connection.
  std::size_t max_message_bytes = 16u << 20;
  /// Most simultaneous connections, >= num_clients; further connects wait in the backlog.
  int max_clients = 256;
  /// Accept connections after the first num_clients (they join the lockstep with their first
  /// simulationStep; until then their commands are served between steps).
  bool accept_late_clients = true;
  /// Return from Run() once every client has left (after num_clients had connected).
  bool exit_when_all_closed = true;
  /// getVersion string.
  std::string version = "UTM TraCI server 0.1 (TraCI 20, SUMO 1.15 compatible)";
};

/// Counters for monitoring and tests (monotonic, readable from any thread).
struct ServerStats {
  std::uint64_t accepted = 0;              ///< connections accepted
  std::uint64_t closed_by_client = 0;      ///< close command or orderly socket shutdown
  std::uint64_t dropped_bad_length = 0;    ///< message length field out of range
  std::uint64_t dropped_timeout = 0;       ///< partial message or idle timeout
  std::uint64_t dropped_socket_error = 0;  ///< reset or other socket error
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
