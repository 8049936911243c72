// TraCI message and command framing. A message is an int32 total length (including those four
// bytes) followed by commands; a command is either the short form `ubyte length, ubyte id,
// content` (length counts all of it, 2..255) or the long form `ubyte 0, int32 length, ubyte id,
// content` (length counts all of it, >= 6). Responses use the same framing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "tools/interop/traci/storage.h"

namespace utm::traci {

/// Longest status description that still fits the short command form (255 - 7 header bytes).
inline constexpr std::size_t kMaxStatusDescription = 248;

/// Appends one command (id in [0, 255]) with `content`, choosing the short form when the whole
/// command fits in 255 bytes and the long form otherwise.
void AppendCommand(Writer& out, int id, std::span<const std::uint8_t> content);

/// Appends a status response `{id, result, description}` in the short form; descriptions longer
/// than kMaxStatusDescription are cut (Python traci reads the status header as three bytes).
/// result is libsumo::RTYPE_OK, RTYPE_NOTIMPLEMENTED or RTYPE_ERR.
void AppendStatus(Writer& out, int id, int result, std::string_view description);

/// Prefixes `body` (the concatenated commands) with the int32 total message length.
std::vector<std::uint8_t> FrameMessage(std::span<const std::uint8_t> body);

/// One command inside a message: its id and its content (after id, up to the command's end).
struct CommandView {
  int id = 0;
  std::span<const std::uint8_t> content;
};

/// Walks the commands of a message body (without the int32 total length).
class CommandCursor {
 public:
  enum class Result {
    kCommand,    ///< *out holds the next command
    kEnd,        ///< body fully consumed
    kMalformed,  ///< framing is broken (length 1, too short, or past the body end); stop here
  };

  explicit CommandCursor(std::span<const std::uint8_t> body) : body_(body) {}

  /// Decodes the next command. After kMalformed, malformed_id() is the id byte if it could be
  /// read (else 0) and all further calls return kMalformed.
  Result Next(CommandView* out);
  int malformed_id() const { return malformed_id_; }
  /// Offset of the next command in the body.
  std::size_t position() const { return pos_; }

 private:
  std::span<const std::uint8_t> body_;
  std::size_t pos_ = 0;
  bool broken_ = false;
  int malformed_id_ = 0;
};

/// Reassembles messages from a byte stream (one instance per connection).
class MessageAssembler {
 public:
  enum class Result {
    kNeedMore,   ///< no complete message buffered yet
    kMessage,    ///< *body holds one message body (without the int32 length)
    kTooLong,    ///< the length field is > max_message_bytes: see too_long(); the message's
                 ///< bytes are discarded as they arrive, and the stream goes on after it
    kBadLength,  ///< the length field is < 4 (negative included): stream cannot be resynced
  };
  /// The message of the last kTooLong.
  struct TooLong {
    std::size_t length = 0;  ///< its length field [bytes]
    int first_id = 0;        ///< the id of its first command (the id byte as sent)
  };

  /// max_message_bytes: largest accepted total message length [bytes], >= 10.
  explicit MessageAssembler(std::size_t max_message_bytes) : max_(max_message_bytes) {}

  /// Appends received bytes (or discards them while a too-long message is skipped).
  void Feed(std::span<const std::uint8_t> data);
  /// Extracts the next complete message, if any. A too-long message is reported as soon as its
  /// first command's id has arrived (10 bytes).
  Result Next(std::vector<std::uint8_t>* body);
  const TooLong& too_long() const { return too_long_; }
  /// True while part of a message is buffered or being skipped (used for the read timeout).
  bool partial() const { return buffer_.size() > consumed_ || skip_ > 0; }
  /// True when Next() has something to report at once: a whole message, an invalid length
  /// field or the head of a too-long message.
  bool first_complete() const;
  /// Bytes buffered and not yet extracted.
  std::size_t buffered() const { return buffer_.size() - consumed_; }

 private:
  std::size_t max_;
  std::vector<std::uint8_t> buffer_;
  std::size_t consumed_ = 0;
  std::size_t skip_ = 0;  ///< bytes of a too-long message still to discard
  TooLong too_long_;
};

}  // namespace utm::traci
