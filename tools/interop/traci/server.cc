#include "tools/interop/traci/server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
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

}  // namespace

struct Server::Impl {
  Impl(Backend& b, ServerOptions o)
      : backend(b), options(std::move(o)), processor(b, options.version) {}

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
  Clock::time_point accept_paused_until{};

  std::atomic<std::uint64_t> accepted{0}, closed_by_client{0}, dropped_bad_length{0},
      dropped_timeout{0}, dropped_socket_error{0}, messages{0}, steps{0};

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
    }
  }

  void Send(Client& c, const Writer& body) {
    const std::vector<std::uint8_t> framed = FrameMessage(body.bytes());
    c.out.insert(c.out.end(), framed.begin(), framed.end());
    c.last_activity = Clock::now();
    Flush(c);
  }

  void Read(Client& c) {
    std::uint8_t buf[65536];
    while (!c.dead) {
      const ssize_t n = ::recv(c.fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n > 0) {
        c.assembler.Feed(std::span(buf, static_cast<std::size_t>(n)));
        c.last_activity = Clock::now();
        if (c.assembler.buffered() > options.max_message_bytes + sizeof buf) break;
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

  bool Allowed(const Client& c, const Client* current, bool gate_open) const {
    if (c.dead || c.closing || c.waiting || !c.out.empty()) return false;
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

  void HandleMessage(Client& c, const std::vector<std::uint8_t>& body) {
    ++messages;
    c.last_activity = Clock::now();
    Writer out;
    const CommandProcessor::Outcome outcome = processor.ProcessMessage(c.session, body, &out);
    Apply(c, outcome, out);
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
    while (progress && !stop.load()) {
      progress = false;
      for (std::size_t i = 0; i < clients.size(); ++i) {
        Client& c = *clients[i];
        const bool gate = GateOpen();
        if (!Allowed(c, Current(), gate)) continue;
        std::vector<std::uint8_t> body;
        const MessageAssembler::Result r = c.assembler.Next(&body);
        if (r == MessageAssembler::Result::kBadLength) {
          Drop(c, dropped_bad_length);
          progress = true;
        } else if (r == MessageAssembler::Result::kMessage) {
          HandleMessage(c, body);
          UpdatePartialTimer(c);
          progress = true;
        }
      }
      RemoveDead();
      if (TryStep() && !more_steps) progress = true;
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
    while (true) {
      if (static_cast<int>(clients.size()) >= options.max_clients) return;
      const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
          accept_paused_until = Clock::now() + std::chrono::milliseconds(100);
        }
        return;  // EAGAIN or a transient error: poll again
      }
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      auto c = std::make_unique<Client>(fd, next_seq++, options.max_message_bytes);
      ++accepted;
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

  void CheckTimeouts() {
    const auto now = Clock::now();
    const auto message_timeout = std::chrono::duration<double>(options.message_timeout_s);
    const bool someone_waits = std::any_of(clients.begin(), clients.end(), [](const auto& c) {
      return !c->dead && c->participant && c->waiting;
    });
    const Client* current = Current();  // the client the lockstep waits for, if any
    for (auto& c : clients) {
      if (c->dead) continue;
      if (c->timing_partial && now - c->partial_since > message_timeout) {
        Drop(*c, dropped_timeout);
      } else if (options.idle_timeout_s > 0 && someone_waits && c->participant && !c->waiting &&
                 (c.get() == current || !c->ordered) && !c->assembler.first_complete() &&
                 now - c->last_activity > std::chrono::duration<double>(options.idle_timeout_s)) {
        Drop(*c, dropped_timeout);
      }
    }
  }

  bool AcceptEnabled() const {
    return listen_fd >= 0 && static_cast<int>(clients.size()) < options.max_clients &&
           Clock::now() >= accept_paused_until;
  }

  int PollTimeoutMs() const {
    if (more_steps) return 0;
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
      if (options.idle_timeout_s > 0 && c->participant && !c->waiting) {
        consider(options.idle_timeout_s -
                 std::chrono::duration<double>(now - c->last_activity).count());
      }
    }
    if (!wait) return -1;
    return *wait <= 0 ? 0 : static_cast<int>(*wait * 1000.0) + 1;
  }
};

Server::Server(Backend& backend, ServerOptions options)
    : impl_(std::make_unique<Impl>(backend, std::move(options))) {
  const ServerOptions& o = impl_->options;
  if (o.port < 0 || o.port > 65535) {
    throw std::invalid_argument("TraCI port must be in [0, 65535], got " + std::to_string(o.port));
  }
  if (o.num_clients < 1 || o.num_clients > 64) {
    throw std::invalid_argument("TraCI num_clients must be in [1, 64], got " +
                                std::to_string(o.num_clients));
  }
  if (!(o.message_timeout_s > 0)) {
    throw std::invalid_argument("TraCI message_timeout_s must be > 0, got " +
                                std::to_string(o.message_timeout_s));
  }
  if (!(o.idle_timeout_s >= 0)) {
    throw std::invalid_argument("TraCI idle_timeout_s must be >= 0, got " +
                                std::to_string(o.idle_timeout_s));
  }
  if (o.max_clients < o.num_clients) {
    throw std::invalid_argument("TraCI max_clients must be >= num_clients, got " +
                                std::to_string(o.max_clients));
  }
  if (o.max_message_bytes < 64) {
    throw std::invalid_argument("TraCI max_message_bytes must be >= 64, got " +
                                std::to_string(o.max_message_bytes));
  }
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
  if (::listen(fd, 64) != 0) throw std::runtime_error(Errno("listen"));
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
      if (c->assembler.buffered() <= s.options.max_message_bytes + 65536) events |= POLLIN;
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
