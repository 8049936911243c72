#include "tools/interop/traci/server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <libsumo/TraCIConstants.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "tools/interop/traci/command_processor.h"
#include "tools/interop/traci/framing.h"

namespace utm::traci {
namespace {

using Clock = std::chrono::steady_clock;

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

struct Client {
  Client(int socket, std::uint64_t sequence, std::size_t max_message)
      : fd(socket), seq(sequence), assembler(max_message) {}

  int fd;
  std::uint64_t seq;  ///< connection order, breaks ties between equal orders
  ClientSession session;
  MessageAssembler assembler;
  std::vector<std::uint8_t> out;  ///< bytes not yet sent
  std::size_t out_pos = 0;
  bool participant = false;  ///< part of the lockstep schedule
  bool late = false;         ///< connected after the first num_clients (SUMO would refuse it)
  bool ordered = false;      ///< scheduled by (order, seq); unordered clients are served freely
  bool has_order = false;
  int order = 0;
  bool waiting = false;  ///< simulationStep pending
  double target = 0.0;   ///< simulation time the pending step aims at [s]
  Writer pending;        ///< responses that precede the pending step's answer
  bool closing = false;  ///< close after flushing `out`
  bool dead = false;
  bool timing_partial = false;
  Clock::time_point partial_since;
  Clock::time_point last_activity = Clock::now();

  std::pair<long long, std::uint64_t> key() const {
    return {has_order ? static_cast<long long>(order) : static_cast<long long>(INT_MAX) + 1, seq};
  }
};

/// True when the first buffered message is incomplete (a read is in progress).
bool Incomplete(const MessageAssembler& a) { return a.partial() && !a.first_complete(); }

CommandLimits LimitsOf(const ServerOptions& o) {
  CommandLimits l;
  l.max_commands_per_message = o.max_commands_per_message;
  l.max_subscriptions = o.max_subscriptions_per_client;
  l.max_string_bytes = o.max_string_bytes;
  l.max_list_items = o.max_list_items;
  l.max_parameter_bytes = o.max_parameter_bytes;
  l.max_answer_bytes = o.max_send_buffer_bytes;
  return l;
}

constexpr double kMaxTimeoutS = 86400.0;           // [s]
constexpr std::size_t kMaxBufferBytes = 1u << 30;  // [bytes]
constexpr int kMaxConnections = 4096;
/// Read size per recv() [bytes].
constexpr std::size_t kReadChunk = 65536;
/// Messages run per ProcessReady() before the sockets get a turn (a client that pipelines many
/// messages must not starve the others).
constexpr int kMessagesPerRound = 1024;
/// Connections accepted (or refused) per poll() round.
constexpr int kAcceptsPerRound = 256;

void CheckTimeout(const char* name, double value, bool zero_allowed) {
  const bool ok =
      std::isfinite(value) && value <= kMaxTimeoutS && (zero_allowed ? value >= 0 : value > 0);
  if (!ok) {
    throw std::invalid_argument(std::string("TraCI ") + name + " must be in " +
                                (zero_allowed ? "[0, " : "(0, ") + "86400] s, got " +
                                std::to_string(value));
  }
}

void CheckSize(const char* name, std::size_t value, std::size_t lo, std::size_t hi) {
  if (value < lo || value > hi) {
    throw std::invalid_argument(std::string("TraCI ") + name + " must be in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                                std::to_string(value));
  }
}

}  // namespace

struct Server::Impl {
  Impl(Backend& b, ServerOptions o)
      : backend(b), options(std::move(o)), processor(b, options.version, LimitsOf(options)) {}

  Backend& backend;
  ServerOptions options;
  CommandProcessor processor;
  int listen_fd = -1;
  int wake_read = -1;
  int wake_write = -1;
  int bound_port = 0;
  std::atomic<bool> stop{false};
  std::vector<std::unique_ptr<Client>> clients;
  std::uint64_t next_seq = 0;
  int initial_accepted = 0;
  bool initial_complete = false;
  /// Steps left before TryStep returns to poll() (a long step-to-time must not starve sockets).
  static constexpr int kStepsPerRound = 256;
  bool more_steps = false;
  bool more_messages = false;  ///< ProcessReady() stopped at kMessagesPerRound
  Clock::time_point accept_paused_until{};

  std::atomic<std::uint64_t> accepted{0}, closed_by_client{0}, dropped_bad_length{0},
      dropped_timeout{0}, dropped_socket_error{0}, dropped_send_buffer{0}, refused_connections{0},
      refused_messages{0}, messages{0}, steps{0};

  void Drop(Client& c, std::atomic<std::uint64_t>& counter) {
    if (c.dead) return;
    c.dead = true;
    ++counter;
  }

  void Flush(Client& c) {
    while (!c.dead && c.out_pos < c.out.size()) {
      const ssize_t n = ::send(c.fd, c.out.data() + c.out_pos, c.out.size() - c.out_pos,
                               MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        c.out_pos += static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        return;
      } else {
        Drop(c, dropped_socket_error);
        return;
      }
    }
    if (c.out_pos == c.out.size()) {
      c.out.clear();
      c.out_pos = 0;
      if (c.closing && !c.dead) {
        c.dead = true;
        ++closed_by_client;
      }
    } else if (c.out_pos > kReadChunk && c.out_pos * 2 > c.out.size()) {
      // Answers queue behind a partly sent one: drop the sent prefix (amortised O(n)).
      c.out.erase(c.out.begin(), c.out.begin() + static_cast<std::ptrdiff_t>(c.out_pos));
      c.out_pos = 0;
    }
  }

  /// Queues one answer (framed in place) and sends what the socket takes. A client whose
  /// unread answers pass max_send_buffer_bytes is dropped.
  void Send(Client& c, const Writer& body) {
    Writer length;
    length.Int(static_cast<std::int32_t>(body.size() + 4));
    c.out.insert(c.out.end(), length.bytes().begin(), length.bytes().end());
    c.out.insert(c.out.end(), body.bytes().begin(), body.bytes().end());
    c.last_activity = Clock::now();
    Flush(c);
    if (!c.dead && c.out.size() - c.out_pos > options.max_send_buffer_bytes) {
      Drop(c, dropped_send_buffer);
    }
  }

  /// Room left in a client's receive buffer [bytes].
  std::size_t ReceiveRoom(const Client& c) const {
    const std::size_t buffered = c.assembler.buffered();
    return buffered >= options.max_receive_buffer_bytes
               ? 0
               : options.max_receive_buffer_bytes - buffered;
  }

  void Read(Client& c) {
    std::uint8_t buf[kReadChunk];
    while (!c.dead) {
      const std::size_t room = std::min(ReceiveRoom(c), sizeof buf);
      if (room == 0) break;  // full: TCP holds the client back until its messages have run
      const ssize_t n = ::recv(c.fd, buf, room, MSG_DONTWAIT);
      if (n > 0) {
        c.assembler.Feed(std::span(buf, static_cast<std::size_t>(n)));
        c.last_activity = Clock::now();
      } else if (n == 0) {
        // Orderly shutdown. Whatever the client still had queued is void: it cannot read answers.
        Drop(c, closed_by_client);
      } else if (errno == EINTR) {
        continue;
      } else if (errno == EAGAIN || errno == EWOULDBLOCK) {
        break;
      } else {
        Drop(c, dropped_socket_error);
      }
    }
    UpdatePartialTimer(c);
  }

  void UpdatePartialTimer(Client& c) {
    const bool incomplete = Incomplete(c.assembler);
    if (incomplete && !c.timing_partial) c.partial_since = Clock::now();
    c.timing_partial = incomplete;
  }

  bool GateOpen() const {
    if (!initial_complete) return false;
    return std::none_of(clients.begin(), clients.end(),
                        [](const auto& c) { return !c->dead && c->participant && !c->ordered; });
  }

  /// The ordered participant whose commands are served now (lowest order that is not waiting).
  Client* Current() const {
    Client* best = nullptr;
    for (const auto& c : clients) {
      if (c->dead || !c->participant || !c->ordered || c->waiting) continue;
      if (best == nullptr || c->key() < best->key()) best = c.get();
    }
    return best;
  }

  /// Whether client c's next message may run now. Unread answers do not hold it back: they
  /// queue, up to max_send_buffer_bytes.
  bool Allowed(const Client& c, const Client* current, bool gate_open) const {
    if (c.dead || c.closing || c.waiting) return false;
    if (!c.participant || !c.ordered) return true;
    return gate_open && &c == current;
  }

  bool SetOrder(Client& c, int order, std::string* error) {
    for (const auto& o : clients) {
      if (o.get() != &c && !o->dead && o->has_order && o->order == order) {
        *error = "Order '" + std::to_string(order) + "' is already taken.";
        return false;
      }
    }
    c.has_order = true;
    c.order = order;
    c.ordered = true;
    return true;
  }

  void Apply(Client& c, CommandProcessor::Outcome outcome, Writer& out) {
    // A target time already reached is answered at once without stepping, as SUMO does. A
    // message of many such steps is answered in this loop: no recursion per command.
    while (outcome.action == CommandProcessor::Action::kStep &&
           processor.Reached(outcome.target_time)) {
      c.participant = true;
      c.ordered = true;
      outcome = processor.ResumeAfterStep(c.session, &out);
    }
    switch (outcome.action) {
      case CommandProcessor::Action::kReply:
        Send(c, out);
        break;
      case CommandProcessor::Action::kClose:
        c.closing = true;
        Send(c, out);
        break;
      case CommandProcessor::Action::kStep:
        c.waiting = true;
        c.target = outcome.target_time;
        c.pending = std::move(out);
        c.participant = true;
        c.ordered = true;
        break;
    }
  }

  void HandleMessage(Client& c, std::vector<std::uint8_t>&& body) {
    ++messages;
    c.last_activity = Clock::now();
    Writer out;
    const CommandProcessor::Outcome outcome =
        processor.ProcessMessage(c.session, std::move(body), &out);
    Apply(c, outcome, out);
  }

  /// Answers a message longer than max_message_bytes (its bytes are being discarded).
  void RefuseMessage(Client& c) {
    ++refused_messages;
    const MessageAssembler::TooLong& m = c.assembler.too_long();
    Writer out;
    AppendStatus(out, m.first_id, libsumo::RTYPE_ERR,
                 "The message of " + std::to_string(m.length) +
                     " bytes is over the server's limit of " +
                     std::to_string(options.max_message_bytes) + " bytes; it is skipped.");
    Send(c, out);
  }

  bool AllParticipantsWaiting() const {
    bool any = false;
    for (const auto& c : clients) {
      if (c->dead || !c->participant) continue;
      if (!c->waiting) return false;
      any = true;
    }
    return any;
  }

  bool TryStep() {
    bool stepped = false;
    int budget = kStepsPerRound;
    more_steps = false;
    while (!stop.load() && initial_complete && AllParticipantsWaiting()) {
      if (budget-- == 0) {
        more_steps = true;  // resume after polling the sockets once
        break;
      }
      backend.Step();
      processor.AfterStep();
      ++steps;
      stepped = true;
      std::vector<Client*> order;
      for (const auto& c : clients) {
        if (!c->dead && c->participant && c->waiting) order.push_back(c.get());
      }
      std::sort(order.begin(), order.end(),
                [](const Client* a, const Client* b) { return a->key() < b->key(); });
      for (Client* c : order) {
        if (!processor.Reached(c->target)) continue;
        c->waiting = false;
        Writer out = std::move(c->pending);
        c->pending = Writer();
        const CommandProcessor::Outcome outcome = processor.ResumeAfterStep(c->session, &out);
        Apply(*c, outcome, out);
      }
      RemoveDead();
    }
    return stepped;
  }

  void ProcessReady() {
    bool progress = true;
    int budget = kMessagesPerRound;
    more_messages = false;
    while (progress && !stop.load()) {
      progress = false;
      for (std::size_t i = 0; i < clients.size(); ++i) {
        Client& c = *clients[i];
        const bool gate = GateOpen();
        if (!Allowed(c, Current(), gate)) continue;
        if (budget == 0) {
          more_messages = true;  // resume after polling the sockets once
          break;
        }
        std::vector<std::uint8_t> body;
        const MessageAssembler::Result r = c.assembler.Next(&body);
        if (r == MessageAssembler::Result::kBadLength) {
          Drop(c, dropped_bad_length);
          progress = true;
        } else if (r == MessageAssembler::Result::kTooLong) {
          --budget;
          RefuseMessage(c);
          UpdatePartialTimer(c);
          progress = true;
        } else if (r == MessageAssembler::Result::kMessage) {
          --budget;
          HandleMessage(c, std::move(body));
          UpdatePartialTimer(c);
          progress = true;
        }
      }
      RemoveDead();
      if (TryStep() && !more_steps) progress = true;
      if (more_messages) return;
    }
  }

  void RemoveDead() {
    for (auto& c : clients) {
      if (c->dead && c->fd >= 0) {
        ::close(c->fd);
        c->fd = -1;
      }
    }
    std::erase_if(clients, [](const auto& c) { return c->dead; });
  }

  void Accept() {
    // Bounded per round: a flood of connections must not keep the loop from the clients.
    for (int round = 0; round < kAcceptsPerRound; ++round) {
      const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
          accept_paused_until = Clock::now() + std::chrono::milliseconds(100);
        }
        return;  // EAGAIN or a transient error: poll again
      }
      if (static_cast<int>(clients.size()) >= options.max_clients) {
        ::close(fd);  // refused at once rather than left waiting in the backlog
        ++refused_connections;
        continue;
      }
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      auto c = std::make_unique<Client>(fd, next_seq++, options.max_message_bytes);
      ++accepted;
      c->late = initial_complete;
      if (!initial_complete) {
        c->participant = true;
        c->ordered = options.num_clients == 1;
        if (++initial_accepted >= options.num_clients) initial_complete = true;
      }
      Client* raw = c.get();
      c->session.set_order = [this, raw](int order, std::string* error) {
        return SetOrder(*raw, order, error);
      };
      clients.push_back(std::move(c));
      if (initial_complete && !options.accept_late_clients) {
        ::close(listen_fd);
        listen_fd = -1;
        return;
      }
    }
  }

  /// How long [s] client c may keep the lockstep waiting in silence (0 = forever): the idle
  /// timeout, or for a late client that joined the lockstep (one SUMO would have refused) the
  /// connection idle timeout when the idle timeout is off.
  double StallTimeout(const Client& c) const {
    if (options.idle_timeout_s > 0) return options.idle_timeout_s;
    return c.late ? options.connection_idle_timeout_s : 0.0;
  }

  void CheckTimeouts() {
    const auto now = Clock::now();
    const auto message_timeout = std::chrono::duration<double>(options.message_timeout_s);
    const auto connection_idle = std::chrono::duration<double>(options.connection_idle_timeout_s);
    const bool someone_waits = std::any_of(clients.begin(), clients.end(), [](const auto& c) {
      return !c->dead && c->participant && c->waiting;
    });
    const Client* current = Current();  // the client the lockstep waits for, if any
    for (auto& c : clients) {
      if (c->dead) continue;
      const auto idle = now - c->last_activity;
      // A started message not completed in time.
      const bool partial = c->timing_partial && now - c->partial_since > message_timeout;
      // A stepping client the lockstep waits for, silent too long.
      const double stall_timeout = StallTimeout(*c);
      const bool stalls = stall_timeout > 0 && someone_waits && c->participant && !c->waiting &&
                          (c.get() == current || !c->ordered) && !c->assembler.first_complete() &&
                          idle > std::chrono::duration<double>(stall_timeout);
      // A connection outside the lockstep without traffic too long.
      const bool unused =
          options.connection_idle_timeout_s > 0 && !c->participant && idle > connection_idle;
      if (partial || stalls || unused) Drop(*c, dropped_timeout);
    }
  }

  bool AcceptEnabled() const { return listen_fd >= 0 && Clock::now() >= accept_paused_until; }

  int PollTimeoutMs() const {
    if (more_steps || more_messages) return 0;
    const auto now = Clock::now();
    std::optional<double> wait;  // [s]
    auto consider = [&](double s) { wait = wait ? std::min(*wait, s) : s; };
    if (listen_fd >= 0 && now < accept_paused_until) {
      consider(std::chrono::duration<double>(accept_paused_until - now).count());
    }
    for (const auto& c : clients) {
      if (c->timing_partial) {
        consider(options.message_timeout_s -
                 std::chrono::duration<double>(now - c->partial_since).count());
      }
      const double idle = std::chrono::duration<double>(now - c->last_activity).count();
      if (StallTimeout(*c) > 0 && c->participant && !c->waiting) {
        consider(StallTimeout(*c) - idle);
      }
      if (options.connection_idle_timeout_s > 0 && !c->participant) {
        consider(options.connection_idle_timeout_s - idle);
      }
    }
    if (!wait) return -1;
    return *wait <= 0 ? 0 : static_cast<int>(std::min(*wait, kMaxTimeoutS) * 1000.0) + 1;
  }
};

void ValidateServerOptions(const ServerOptions& o) {
  if (o.port < 0 || o.port > 65535) {
    throw std::invalid_argument("TraCI port must be in [0, 65535], got " + std::to_string(o.port));
  }
  if (o.num_clients < 1 || o.num_clients > 64) {
    throw std::invalid_argument("TraCI num_clients must be in [1, 64], got " +
                                std::to_string(o.num_clients));
  }
  CheckTimeout("message_timeout_s", o.message_timeout_s, false);
  CheckTimeout("idle_timeout_s", o.idle_timeout_s, true);
  CheckTimeout("connection_idle_timeout_s", o.connection_idle_timeout_s, true);
  if (o.max_clients < o.num_clients || o.max_clients > kMaxConnections) {
    throw std::invalid_argument("TraCI max_clients must be in [num_clients, " +
                                std::to_string(kMaxConnections) + "], got " +
                                std::to_string(o.max_clients));
  }
  CheckSize("max_message_bytes", o.max_message_bytes, 64, kMaxBufferBytes);
  CheckSize("max_receive_buffer_bytes", o.max_receive_buffer_bytes, o.max_message_bytes,
            kMaxBufferBytes);
  CheckSize("max_send_buffer_bytes", o.max_send_buffer_bytes, 1024, kMaxBufferBytes);
  const std::size_t any = std::numeric_limits<std::size_t>::max();
  CheckSize("max_commands_per_message", o.max_commands_per_message, 1, any);
  CheckSize("max_subscriptions_per_client", o.max_subscriptions_per_client, 1, any);
  CheckSize("max_string_bytes", o.max_string_bytes, 1, o.max_message_bytes);
  CheckSize("max_list_items", o.max_list_items, 1, any);
  CheckSize("max_parameter_bytes", o.max_parameter_bytes, 1, any);
}

Server::Server(Backend& backend, ServerOptions options)
    : impl_(std::make_unique<Impl>(backend, std::move(options))) {
  const ServerOptions& o = impl_->options;
  ValidateServerOptions(o);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(o.port));
  if (::inet_pton(AF_INET, o.bind_address.c_str(), &addr.sin_addr) != 1) {
    throw std::invalid_argument("TraCI bind address must be an IPv4 address, got '" +
                                o.bind_address + "'");
  }
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_NONBLOCK | O_CLOEXEC) != 0) throw std::runtime_error(Errno("pipe2"));
  impl_->wake_read = pipe_fds[0];
  impl_->wake_write = pipe_fds[1];
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(Errno("socket"));
  impl_->listen_fd = fd;
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    throw std::runtime_error(
        Errno("TraCI bind to " + o.bind_address + ":" + std::to_string(o.port)));
  }
  // A deep backlog: a burst of connections is accepted (or refused) at once instead of having
  // its SYNs dropped and retried a second later.
  if (::listen(fd, SOMAXCONN) != 0) throw std::runtime_error(Errno("listen"));
  socklen_t len = sizeof addr;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    throw std::runtime_error(Errno("getsockname"));
  }
  impl_->bound_port = ntohs(addr.sin_port);
}

Server::~Server() {
  for (auto& c : impl_->clients) {
    if (c->fd >= 0) ::close(c->fd);
  }
  if (impl_->listen_fd >= 0) ::close(impl_->listen_fd);
  if (impl_->wake_read >= 0) ::close(impl_->wake_read);
  if (impl_->wake_write >= 0) ::close(impl_->wake_write);
}

int Server::port() const { return impl_->bound_port; }

void Server::Stop() {
  impl_->stop.store(true);
  const std::uint8_t b = 1;
  [[maybe_unused]] const ssize_t n = ::write(impl_->wake_write, &b, 1);
}

ServerStats Server::stats() const {
  const Impl& i = *impl_;
  return {i.accepted.load(),
          i.closed_by_client.load(),
          i.dropped_bad_length.load(),
          i.dropped_timeout.load(),
          i.dropped_socket_error.load(),
          i.dropped_send_buffer.load(),
          i.refused_connections.load(),
          i.refused_messages.load(),
          i.messages.load(),
          i.steps.load()};
}

void Server::Run() {
  Impl& s = *impl_;
  std::vector<pollfd> fds;
  while (!s.stop.load()) {
    if (s.options.exit_when_all_closed && s.initial_complete && s.clients.empty()) return;
    fds.clear();
    fds.push_back({s.wake_read, POLLIN, 0});
    const bool listening = s.AcceptEnabled();
    if (listening) fds.push_back({s.listen_fd, POLLIN, 0});
    const std::size_t first_client = fds.size();
    for (const auto& c : s.clients) {
      short events = POLLRDHUP;
      if (s.ReceiveRoom(*c) > 0) events |= POLLIN;
      if (!c->out.empty()) events |= POLLOUT;
      fds.push_back({c->fd, events, 0});
    }
    const int ready = ::poll(fds.data(), fds.size(), s.PollTimeoutMs());
    if (ready < 0 && errno != EINTR) throw std::runtime_error(Errno("poll"));
    if (ready > 0) {
      if (fds[0].revents & POLLIN) {
        std::uint8_t drain[64];
        while (::read(s.wake_read, drain, sizeof drain) > 0) {
        }
      }
      if (listening && (fds[1].revents & POLLIN)) s.Accept();
      for (std::size_t i = first_client; i < fds.size(); ++i) {
        Client& c = *s.clients[i - first_client];
        const short rev = fds[i].revents;
        if (rev & POLLOUT) s.Flush(c);
        if (rev & (POLLIN | POLLRDHUP | POLLHUP | POLLERR)) s.Read(c);
        if ((rev & (POLLRDHUP | POLLHUP | POLLERR)) && !c.dead) {
          // Peer is gone or half-closed: it can no longer take part in the lockstep.
          s.Drop(c, (rev & POLLERR) ? s.dropped_socket_error : s.closed_by_client);
        }
      }
    }
    s.CheckTimeouts();
    s.RemoveDead();
    s.ProcessReady();
  }
}

}  // namespace utm::traci
