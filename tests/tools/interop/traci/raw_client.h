// Minimal blocking TraCI client over a raw socket, for server tests that need byte-level
// control (malformed input, partial messages, several clients in one process).
#pragma once

#include <arpa/inet.h>
#include <libsumo/TraCIConstants.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/interop/traci/framing.h"
#include "tools/interop/traci/storage.h"

namespace utm::traci::testing {

class RawClient {
 public:
  /// receive_buffer_bytes > 0 sets SO_RCVBUF before connecting (a small TCP window, for tests
  /// of clients that do not read).
  explicit RawClient(int port, int receive_buffer_bytes = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error("socket failed");
    if (receive_buffer_bytes > 0) {
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
    }
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd_);
      throw std::runtime_error("connect failed");
    }
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  ~RawClient() { Close(); }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  /// Closes with RST instead of FIN (abrupt vanish).
  void Abort() {
    linger l{1, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_LINGER, &l, sizeof l);
    Close();
  }

  bool SendRaw(std::span<const std::uint8_t> bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }
  /// Sends `body` (commands) framed as one message.
  bool Send(const Writer& body) { return SendRaw(FrameMessage(body.bytes())); }

  /// Receives one message body; nullopt on EOF, error or timeout.
  std::optional<std::vector<std::uint8_t>> Receive(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    std::vector<std::uint8_t> head;
    if (!ReadExact(4, timeout, &head)) return std::nullopt;
    Reader r(head);
    const std::int32_t length = r.Int();
    if (length < 4) return std::nullopt;
    std::vector<std::uint8_t> body;
    if (!ReadExact(static_cast<std::size_t>(length - 4), timeout, &body)) return std::nullopt;
    return body;
  }

  /// True when the server closed the connection within timeout (EOF or reset).
  bool WaitClosed(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::uint8_t b[4096];
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) > 0) {
        const ssize_t n = ::recv(fd_, b, sizeof b, 0);
        if (n <= 0) return true;
      }
    }
    return false;
  }

  /// Sends one command and returns the response body (nullopt on failure).
  std::optional<std::vector<std::uint8_t>> Call(int id, const Writer& content) {
    Writer body;
    AppendCommand(body, id, content.bytes());
    if (!Send(body)) return std::nullopt;
    return Receive();
  }

 private:
  bool ReadExact(std::size_t n, std::chrono::milliseconds timeout, std::vector<std::uint8_t>* out) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    out->resize(n);
    std::size_t got = 0;
    while (got < n) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
      const ssize_t r = ::recv(fd_, out->data() + got, n - got, 0);
      if (r <= 0) return false;
      got += static_cast<std::size_t>(r);
    }
    return true;
  }

  int fd_ = -1;
};

/// A decoded status response.
struct Status {
  int id = -1;
  int result = -1;
  std::string description;
};

/// Reads one status (short form, as the server writes it) and checks its length field.
inline std::optional<Status> ReadStatus(Reader& r) {
  const std::size_t start = r.position();
  const int length = r.UByte();
  Status s;
  s.id = r.UByte();
  s.result = r.UByte();
  s.description = r.String();
  if (!r.ok() || r.position() - start != static_cast<std::size_t>(length)) return std::nullopt;
  return s;
}

/// The statuses in an answer: its commands whose id is one of `requests` (result commands carry
/// other ids: request + 0x10).
inline std::vector<Status> StatusesOf(std::span<const std::uint8_t> answer,
                                      const std::set<int>& requests) {
  std::vector<Status> out;
  CommandCursor cursor(answer);
  CommandView cmd;
  while (cursor.Next(&cmd) == CommandCursor::Result::kCommand) {
    if (requests.count(cmd.id) == 0) continue;
    Reader r(cmd.content);
    Status s;
    s.id = cmd.id;
    s.result = r.UByte();
    s.description = r.String();
    out.push_back(s);
  }
  return out;
}

/// Content helpers for the commands the tests send.
inline Writer SimStepContent(double t) {
  Writer w;
  w.Double(t);
  return w;
}
inline Writer GetVarContent(int var, const std::string& id) {
  Writer w;
  w.UByte(var);
  w.String(id);
  return w;
}
inline Writer OrderContent(int order) {
  Writer w;
  w.Int(order);
  return w;
}
inline Writer MoveToXYContent(const std::string& id, double x, double y) {
  Writer w;
  w.UByte(libsumo::MOVE_TO_XY);
  w.String(id);
  w.UByte(libsumo::TYPE_COMPOUND);
  w.Int(6);
  w.TypedString("");
  w.TypedInt(0);
  w.TypedDouble(x);
  w.TypedDouble(y);
  w.TypedDouble(libsumo::INVALID_DOUBLE_VALUE);
  w.UByte(libsumo::TYPE_BYTE);
  w.Byte(2);
  return w;
}

inline Writer SetParameterContent(const std::string& id, const std::string& key,
                                  const std::string& value) {
  Writer w;
  w.UByte(libsumo::VAR_PARAMETER);
  w.String(id);
  w.UByte(libsumo::TYPE_COMPOUND);
  w.Int(2);
  w.TypedString(key);
  w.TypedString(value);
  return w;
}
/// Variable subscription (vehicle or simulation domain) of `vars`, open-ended.
inline Writer SubscribeContent(const std::string& id, const std::vector<int>& vars) {
  Writer w;
  w.Double(libsumo::INVALID_DOUBLE_VALUE);
  w.Double(libsumo::INVALID_DOUBLE_VALUE);
  w.String(id);
  w.UByte(static_cast<int>(vars.size()));
  for (const int v : vars) w.UByte(v);
  return w;
}

}  // namespace utm::traci::testing
